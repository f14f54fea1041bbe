// The only translation unit that includes hdf5.h. See hdf5_file.h and docs/formats.md.
//
// Storage choices (measured; docs/formats.md "Storage and integrity"):
//  * datasets up to kCompactBytes are compact: stored inside their object header;
//  * larger ones are chunked (~1 MiB chunks) with the Fletcher-32 checksum filter and no
//    compression: deflate, even at level 1 with shuffle, made writes ~50x slower for ~10%
//    less space on pose arrays; the checksum costs a few percent.
//  * files use the HDF5 1.8 object format (superblock v2, object headers with checksums),
//    readable by any HDF5 >= 1.8 (h5py included).
//  So every byte of every dataset this layer writes is covered by a checksum, and a file
//  that lost its tail or had blocks zeroed (a crash, a bad copy) reads as an error, not data.
//  * strings are fixed-length, null-padded UTF-8; readers also accept variable-length ones.
#include "common/io/hdf5_file.h"

#include <hdf5.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "common/io/atomic_output.h"
#include "common/util/errors.h"
#include "common/util/input_file.h"

namespace ebcs::h5 {
namespace {

constexpr size_t kCompactBytes = size_t(16) << 10;  // compact up to 16 KiB
constexpr size_t kChunkBytes = size_t(1) << 20;     // target chunk size

// HDF5 1.10 keeps a file's id registered when H5Fclose fails (a full disk, a quota, an I/O
// error while it flushes), although it has already freed the file's structures; its atexit
// handler (H5_term_library -> H5F_term_package) then closes that id again and the process dies
// of SIGSEGV after the error was reported (gdb: H5F__close_cb from H5I_clear_type at exit).
// ebcs closes every file explicitly and publishes an output only after its close succeeded, so
// the cleanup at exit has nothing to do: skip it. H5dont_atexit works only before the
// library's first use, hence a static initializer (no other code calls HDF5 before main).
[[maybe_unused]] const bool kNoHdf5Atexit = (H5dont_atexit(), true);

// HDF5's error stack printing is per thread in a thread-safe build: silence it on every
// entry from a new thread.
void quiet() {
  thread_local bool done = false;
  if (!done) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    done = true;
  }
}

// The innermost messages of HDF5's current error stack (then cleared), for messages.
std::string h5_detail() {
  std::vector<std::string> descs;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
        auto* out = static_cast<std::vector<std::string>*>(data);
        if (e->desc && *e->desc && out->size() < 2) out->push_back(e->desc);
        return 0;
      },
      &descs);
  H5Eclear2(H5E_DEFAULT);
  std::string s;
  for (const auto& d : descs) s += (s.empty() ? "" : "; ") + d;
  // The file drivers' messages have a line break after the time ("time = ...\n, filename");
  // an error message is one line.
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s.empty() ? "HDF5 error" : s;
}

// An owned HDF5 id of any kind, closed at scope exit.
class Id {
 public:
  Id() = default;
  explicit Id(hid_t id) : id_(id) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, -1)) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
    }
    return *this;
  }
  ~Id() { reset(); }
  void reset() {
    if (id_ < 0) return;
    switch (H5Iget_type(id_)) {
      case H5I_FILE:
        H5Fclose(id_);
        break;
      case H5I_GROUP:
        H5Gclose(id_);
        break;
      case H5I_DATASET:
        H5Dclose(id_);
        break;
      case H5I_DATATYPE:
        H5Tclose(id_);
        break;
      case H5I_DATASPACE:
        H5Sclose(id_);
        break;
      case H5I_ATTR:
        H5Aclose(id_);
        break;
      case H5I_GENPROP_LST:
        H5Pclose(id_);
        break;
      default:
        H5Idec_ref(id_);
        break;
    }
    id_ = -1;
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
};

void close_object(int64_t id) {
  if (id < 0) return;
  quiet();
  if (H5Iget_type(id) == H5I_FILE)
    H5Fclose(id);
  else
    H5Oclose(id);
  H5Eclear2(H5E_DEFAULT);
}

[[noreturn]] void fail_write(const std::string& file, const std::string& what) {
  throw std::runtime_error(file + ": " + what + ": " + h5_detail());
}

std::string describe_type(hid_t t) {
  switch (H5Tget_class(t)) {
    case H5T_INTEGER:
      return std::string(H5Tget_sign(t) == H5T_SGN_NONE ? "uint" : "int") +
             std::to_string(8 * H5Tget_size(t));
    case H5T_FLOAT:
      return "float" + std::to_string(8 * H5Tget_size(t));
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    case H5T_ENUM:
      return "enum";
    case H5T_ARRAY:
      return "array";
    case H5T_VLEN:
      return "variable-length sequence";
    case H5T_BITFIELD:
      return "bitfield";
    case H5T_OPAQUE:
      return "opaque";
    case H5T_REFERENCE:
      return "reference";
    case H5T_TIME:
      return "time";
    default:
      return "unknown type";
  }
}

// What a reader expects of the stored element type.
struct ElementSpec {
  hid_t mem;        // native memory type
  hid_t file;       // little-endian file type
  H5T_class_t cls;  // H5T_INTEGER or H5T_FLOAT
  size_t size;
  bool is_signed;
  const char* name;
};

template <typename T>
ElementSpec spec();
template <>
ElementSpec spec<double>() {
  return {H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, H5T_FLOAT, 8, true, "float64"};
}
template <>
ElementSpec spec<float>() {
  return {H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, H5T_FLOAT, 4, true, "float32"};
}
template <>
ElementSpec spec<int64_t>() {
  return {H5T_NATIVE_INT64, H5T_STD_I64LE, H5T_INTEGER, 8, true, "int64"};
}
template <>
ElementSpec spec<int32_t>() {
  return {H5T_NATIVE_INT32, H5T_STD_I32LE, H5T_INTEGER, 4, true, "int32"};
}
template <>
ElementSpec spec<int8_t>() {
  return {H5T_NATIVE_INT8, H5T_STD_I8LE, H5T_INTEGER, 1, true, "int8"};
}
template <>
ElementSpec spec<uint8_t>() {
  return {H5T_NATIVE_UINT8, H5T_STD_U8LE, H5T_INTEGER, 1, false, "uint8"};
}

bool type_matches(hid_t t, const ElementSpec& s) {
  if (H5Tget_class(t) != s.cls || H5Tget_size(t) != s.size) return false;
  if (s.cls == H5T_INTEGER) return (H5Tget_sign(t) != H5T_SGN_NONE) == s.is_signed;
  return true;
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return "a scalar";
  std::string s = std::to_string(dims.size()) + "-D (";
  for (size_t i = 0; i < dims.size(); ++i) s += (i ? " x " : "") + std::to_string(dims[i]);
  return s + ")";
}

// Link creation with missing intermediate groups.
Id intermediate_lcpl() {
  Id lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return lcpl;
}

// A fixed-length, null-padded UTF-8 string type of `size` bytes (at least 1).
Id fixed_string_type(size_t size) {
  Id t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), std::max<size_t>(size, 1));
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

void check_no_nul(const std::string& s, const std::string& what) {
  if (s.find('\0') != std::string::npos)
    throw std::invalid_argument(what + ": strings stored in HDF5 files cannot contain NUL");
}

// Reads `count` strings of the string type `ftype` through `reader` (H5Dread or H5Aread
// bound to its object). Handles fixed- and variable-length strings.
template <typename Reader>
bool read_string_elements(hid_t ftype, hid_t space, size_t count, Reader reader,
                          std::vector<std::string>& out) {
  out.clear();
  if (H5Tis_variable_str(ftype) > 0) {
    Id mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(ftype));
    std::vector<char*> ptrs(count, nullptr);
    if (count && reader(mem.get(), ptrs.data()) < 0) return false;
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    if (count) H5Dvlen_reclaim(mem.get(), space, H5P_DEFAULT, ptrs.data());
    return true;
  }
  size_t size = H5Tget_size(ftype);
  Id mem(H5Tcopy(ftype));
  std::vector<char> buf(count * size);
  if (count && reader(mem.get(), buf.data()) < 0) return false;
  bool spacepad = H5Tget_strpad(ftype) == H5T_STR_SPACEPAD;
  for (size_t i = 0; i < count; ++i) {
    const char* p = buf.data() + i * size;
    size_t len = strnlen(p, size);
    if (spacepad)
      while (len > 0 && p[len - 1] == ' ') --len;
    out.emplace_back(p, len);
  }
  return true;
}

off_t file_size_of(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? st.st_size : -1;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Group

Group::Group(Group&& o) noexcept : id_(std::exchange(o.id_, -1)), path_(std::move(o.path_)) {}
Group& Group::operator=(Group&& o) noexcept {
  if (this != &o) {
    close_object(id_);
    id_ = std::exchange(o.id_, -1);
    path_ = std::move(o.path_);
  }
  return *this;
}
Group::~Group() { close_object(id_); }

namespace {
// "a/b" for the object `name` below the object `id` (no leading slash; "" for the root).
std::string object_path(hid_t id, const std::string& name) {
  std::string base;
  if (id >= 0) {
    ssize_t n = H5Iget_name(id, nullptr, 0);
    if (n > 0) {
      base.resize(size_t(n) + 1);
      H5Iget_name(id, base.data(), base.size());
      base.resize(size_t(n));
    }
    H5Eclear2(H5E_DEFAULT);
  }
  if (!name.empty() && name[0] == '/') base.clear();
  std::string s = base.empty() || base == "/" ? std::string() : base + "/";
  s += name;
  while (!s.empty() && s[0] == '/') s.erase(0, 1);
  return s.empty() ? "/" : s;
}

void require_open(int64_t id, const std::string& path) {
  if (id < 0)
    throw std::logic_error("HDF5 object" + (path.empty() ? "" : " of " + path) +
                           " used after close or before open");
}
}  // namespace

bool Group::has(const std::string& name) const {
  quiet();
  require_open(id_, path_);
  if (name.empty()) return false;
  // H5Lexists fails (rather than answering no) when an intermediate group is missing.
  std::string prefix;
  size_t pos = 0;
  if (name[0] == '/') prefix = "/", pos = 1;
  while (pos <= name.size()) {
    size_t next = name.find('/', pos);
    if (next == std::string::npos) next = name.size();
    if (next > pos) {
      if (!prefix.empty() && prefix.back() != '/') prefix += '/';
      prefix += name.substr(pos, next - pos);
      htri_t e = H5Lexists(id_, prefix.c_str(), H5P_DEFAULT);
      if (e <= 0) {
        H5Eclear2(H5E_DEFAULT);
        return false;
      }
    }
    pos = next + 1;
  }
  htri_t e = H5Oexists_by_name(id_, name.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

Group Group::create_group(const std::string& name) const {
  quiet();
  require_open(id_, path_);
  Id lcpl = intermediate_lcpl();
  hid_t g = H5Gcreate2(id_, name.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) fail_write(path_, "cannot create group '" + object_path(id_, name) + "'");
  return Group(g, path_);
}

Group Group::open_group(const std::string& name) const {
  quiet();
  require_open(id_, path_);
  if (!has(name)) throw InputError(path_ + ": missing group '" + object_path(id_, name) + "'");
  Id obj(H5Oopen(id_, name.c_str(), H5P_DEFAULT));
  if (!obj.ok())
    throw InputError(path_ + ": cannot open group '" + object_path(id_, name) +
                     "' (truncated or corrupt: " + h5_detail() + ")");
  if (H5Iget_type(obj.get()) != H5I_GROUP)
    throw InputError(path_ + ": '" + object_path(id_, name) + "' is not a group");
  hid_t g = H5Gopen2(id_, name.c_str(), H5P_DEFAULT);
  if (g < 0)
    throw InputError(path_ + ": cannot open group '" + object_path(id_, name) +
                     "': " + h5_detail());
  return Group(g, path_);
}

namespace {
herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}
herr_t collect_attr(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> Group::child_names() const {
  quiet();
  require_open(id_, path_);
  std::vector<std::string> names;
  if (H5Literate(id_, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_link, &names) < 0)
    throw InputError(path_ + ": cannot list '" + object_path(id_, "") + "': " + h5_detail());
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> Group::attr_names() const {
  quiet();
  require_open(id_, path_);
  std::vector<std::string> names;
  if (H5Aiterate2(id_, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_attr, &names) < 0)
    throw InputError(path_ + ": cannot list the attributes of '" + object_path(id_, "") +
                     "': " + h5_detail());
  std::sort(names.begin(), names.end());
  return names;
}

namespace {

// An open dataset with its type and shape, for readers.
struct OpenDataset {
  Id dset, type, space;
  std::vector<hsize_t> dims;  // empty for a scalar
  std::string where;          // "a/b"
};

OpenDataset open_dataset(const Group& g, hid_t gid, const std::string& name) {
  OpenDataset d;
  d.where = object_path(gid, name);
  const std::string& file = g.path();
  if (!g.has(name)) throw InputError(file + ": missing dataset '" + d.where + "'");
  Id obj(H5Oopen(gid, name.c_str(), H5P_DEFAULT));
  if (!obj.ok())
    throw InputError(file + ": cannot open dataset '" + d.where +
                     "' (truncated or corrupt: " + h5_detail() + ")");
  if (H5Iget_type(obj.get()) != H5I_DATASET)
    throw InputError(file + ": '" + d.where + "' is a group, not a dataset");
  d.dset = std::move(obj);
  d.type = Id(H5Dget_type(d.dset.get()));
  d.space = Id(H5Dget_space(d.dset.get()));
  if (!d.type.ok() || !d.space.ok())
    throw InputError(file + ": cannot read the type or shape of dataset '" + d.where +
                     "' (truncated or corrupt: " + h5_detail() + ")");
  H5S_class_t sc = H5Sget_simple_extent_type(d.space.get());
  if (sc == H5S_SIMPLE) {
    int rank = H5Sget_simple_extent_ndims(d.space.get());
    if (rank < 0) throw InputError(file + ": corrupt shape of dataset '" + d.where + "'");
    d.dims.resize(size_t(rank));
    H5Sget_simple_extent_dims(d.space.get(), d.dims.data(), nullptr);
  } else if (sc != H5S_SCALAR) {
    throw InputError(file + ": dataset '" + d.where + "' has no data space (null or corrupt)");
  }
  return d;
}

// Checks that every element of the dataset was actually stored inside the file, so that a
// truncated or partly written file errors instead of returning fill values or zeros.
void check_storage(const std::string& file, OpenDataset& d, size_t n, size_t elem_size) {
  if (n == 0) return;
  Id dcpl(H5Dget_create_plist(d.dset.get()));
  H5D_layout_t layout = dcpl.ok() ? H5Pget_layout(dcpl.get()) : H5D_LAYOUT_ERROR;
  hsize_t stored = H5Dget_storage_size(d.dset.get());
  if (layout == H5D_CONTIGUOUS) {
    haddr_t offset = H5Dget_offset(d.dset.get());
    off_t fsize = file_size_of(file);
    if (stored < hsize_t(n) * elem_size || offset == HADDR_UNDEF ||
        (fsize >= 0 && offset + stored > hsize_t(fsize)))
      throw InputError(file + ": dataset '" + d.where +
                       "' is not completely stored (truncated or incomplete file)");
  } else if (layout == H5D_CHUNKED) {
    int rank = int(d.dims.size());
    std::vector<hsize_t> chunk(size_t(std::max(rank, 1)));
    if (H5Pget_chunk(dcpl.get(), rank, chunk.data()) != rank)
      throw InputError(file + ": corrupt chunk layout of dataset '" + d.where + "'");
    hsize_t expected = 1;
    for (int i = 0; i < rank; ++i)
      expected *= (d.dims[size_t(i)] + chunk[size_t(i)] - 1) / chunk[size_t(i)];
    hsize_t have = 0;
    if (H5Dget_num_chunks(d.dset.get(), d.space.get(), &have) < 0 || have != expected)
      throw InputError(file + ": dataset '" + d.where + "' has " + std::to_string(have) +
                       " of its " + std::to_string(expected) +
                       " chunks (truncated or incomplete file)");
  } else if (layout == H5D_COMPACT) {
    // stored inside the object header, which HDF5 checksums
  } else {
    throw InputError(file + ": dataset '" + d.where + "' has an unsupported storage layout");
  }
  H5Eclear2(H5E_DEFAULT);
}

// The creation property list for a dataset of `rows` elements (rows x cols for 2-D) of
// `elem` bytes: compact when small, else chunked along the rows with Fletcher-32.
Id dataset_plist(const std::vector<hsize_t>& dims, size_t elem) {
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE));
  size_t count = 1;
  for (hsize_t d : dims) count *= size_t(d);
  size_t bytes = count * elem;
  if (bytes <= kCompactBytes || dims.empty()) {
    H5Pset_layout(dcpl.get(), H5D_COMPACT);
  } else {
    size_t row_bytes = elem;
    for (size_t i = 1; i < dims.size(); ++i) row_bytes *= size_t(dims[i]);
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::min<hsize_t>(dims[0], std::max<size_t>(1, kChunkBytes / row_bytes));
    H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data());
    H5Pset_fletcher32(dcpl.get());
  }
  H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
  return dcpl;
}

template <typename T>
void write_array(const Group& g, hid_t gid, const std::string& name, const T* data, size_t size,
                 size_t cols) {
  quiet();
  require_open(gid, g.path());
  const std::string& file = g.path();
  std::string where = object_path(gid, name);
  if (cols == 0 || size % cols != 0)
    throw std::invalid_argument(file + ": dataset '" + where + "': " + std::to_string(size) +
                                " elements do not fill " + std::to_string(cols) + " columns");
  if (g.has(name)) throw std::runtime_error(file + ": dataset '" + where + "' already exists");
  ElementSpec s = spec<T>();
  hsize_t rows = size / cols;
  std::vector<hsize_t> dims =
      cols == 1 ? std::vector<hsize_t>{rows} : std::vector<hsize_t>{rows, hsize_t(cols)};
  Id space(H5Screate_simple(int(dims.size()), dims.data(), nullptr));
  Id dcpl = dataset_plist(dims, sizeof(T));
  Id lcpl = intermediate_lcpl();
  Id dset(H5Dcreate2(gid, name.c_str(), s.file, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT));
  if (!dset.ok()) fail_write(file, "cannot create dataset '" + where + "'");
  if (size && H5Dwrite(dset.get(), s.mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail_write(file, "cannot write dataset '" + where + "'");
}

// Opens a dataset for reading as T with `cols` columns (the checks of the read_* functions);
// `n` gets its element count.
template <typename T>
OpenDataset open_array(const Group& g, hid_t gid, const std::string& name, size_t cols,
                       size_t& count) {
  quiet();
  require_open(gid, g.path());
  const std::string& file = g.path();
  OpenDataset d = open_dataset(g, gid, name);
  ElementSpec s = spec<T>();
  if (!type_matches(d.type.get(), s))
    throw InputError(file + ": dataset '" + d.where + "' has type " + describe_type(d.type.get()) +
                     ", expected " + s.name);
  bool shape_ok = false;
  std::string expected;
  if (cols == 0) {
    shape_ok = d.dims.size() == 1 || d.dims.size() == 2;
    expected = "a 1-D or 2-D array";
  } else if (cols == 1) {
    shape_ok = d.dims.size() == 1 || (d.dims.size() == 2 && d.dims[1] == 1);
    expected = "a 1-D array";
  } else {
    shape_ok = d.dims.size() == 2 && d.dims[1] == cols;
    expected = "a 2-D array with " + std::to_string(cols) + " columns";
  }
  if (!shape_ok)
    throw InputError(file + ": dataset '" + d.where + "' is " + shape_text(d.dims) + ", expected " +
                     expected);
  hsize_t n = 1;
  for (hsize_t x : d.dims) {
    if (x != 0 && n > (hsize_t(1) << 62) / x / sizeof(T))
      throw InputError(file + ": dataset '" + d.where + "' is implausibly large (corrupt)");
    n *= x;
  }
  check_storage(file, d, size_t(n), sizeof(T));
  count = size_t(n);
  return d;
}

template <typename T>
void read_opened(const Group& g, OpenDataset& d, size_t count, T* out) {
  if (count && H5Dread(d.dset.get(), spec<T>().mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
    throw InputError(g.path() + ": cannot read dataset '" + d.where +
                     "' (truncated or corrupt: " + h5_detail() + ")");
}

template <typename T>
std::vector<T> read_array(const Group& g, hid_t gid, const std::string& name, size_t cols) {
  size_t n = 0;
  OpenDataset d = open_array<T>(g, gid, name, cols, n);
  std::vector<T> out(n);
  read_opened(g, d, n, out.data());
  return out;
}

}  // namespace

void Group::write(const std::string& n, const std::vector<double>& v, size_t c) const {
  write_array(*this, id_, n, v.data(), v.size(), c);
}
void Group::write(const std::string& n, const std::vector<float>& v, size_t c) const {
  write_array(*this, id_, n, v.data(), v.size(), c);
}
void Group::write(const std::string& n, const std::vector<int64_t>& v, size_t c) const {
  write_array(*this, id_, n, v.data(), v.size(), c);
}
void Group::write(const std::string& n, const std::vector<int32_t>& v, size_t c) const {
  write_array(*this, id_, n, v.data(), v.size(), c);
}
void Group::write(const std::string& n, const std::vector<int8_t>& v, size_t c) const {
  write_array(*this, id_, n, v.data(), v.size(), c);
}
void Group::write(const std::string& n, const std::vector<uint8_t>& v, size_t c) const {
  write_array(*this, id_, n, v.data(), v.size(), c);
}
std::vector<double> Group::read_double(const std::string& n, size_t c) const {
  return read_array<double>(*this, id_, n, c);
}
std::vector<float> Group::read_float(const std::string& n, size_t c) const {
  return read_array<float>(*this, id_, n, c);
}
std::vector<int64_t> Group::read_int64(const std::string& n, size_t c) const {
  return read_array<int64_t>(*this, id_, n, c);
}
std::vector<int32_t> Group::read_int32(const std::string& n, size_t c) const {
  return read_array<int32_t>(*this, id_, n, c);
}
std::vector<int8_t> Group::read_int8(const std::string& n, size_t c) const {
  return read_array<int8_t>(*this, id_, n, c);
}
std::vector<uint8_t> Group::read_uint8(const std::string& n, size_t c) const {
  return read_array<uint8_t>(*this, id_, n, c);
}

template <typename T, size_t K>
void Group::write_rows(const std::string& n, const std::vector<std::array<T, K>>& v) const {
  static_assert(sizeof(std::array<T, K>) == K * sizeof(T), "rows must be contiguous");
  write_array(*this, id_, n, v.empty() ? nullptr : v.front().data(), v.size() * K, K);
}
template <typename T, size_t K>
std::vector<std::array<T, K>> Group::read_rows(const std::string& n) const {
  static_assert(sizeof(std::array<T, K>) == K * sizeof(T), "rows must be contiguous");
  size_t count = 0;
  OpenDataset d = open_array<T>(*this, id_, n, K, count);
  std::vector<std::array<T, K>> out(count / K);
  read_opened(*this, d, count, out.empty() ? nullptr : out.front().data());
  return out;
}
#define EBCS_H5_ROWS(T, K)                                                                      \
  template void Group::write_rows<T, K>(const std::string&, const std::vector<std::array<T, K>>&) \
      const;                                                                                    \
  template std::vector<std::array<T, K>> Group::read_rows<T, K>(const std::string&) const;
EBCS_H5_ROWS(double, 3)
EBCS_H5_ROWS(int32_t, 2)
EBCS_H5_ROWS(int32_t, 3)
EBCS_H5_ROWS(int32_t, 4)
EBCS_H5_ROWS(int8_t, 2)
EBCS_H5_ROWS(int8_t, 3)
EBCS_H5_ROWS(int8_t, 4)
#undef EBCS_H5_ROWS

std::vector<uint64_t> Group::shape(const std::string& name) const {
  quiet();
  require_open(id_, path_);
  OpenDataset d = open_dataset(*this, id_, name);
  return std::vector<uint64_t>(d.dims.begin(), d.dims.end());
}

// --- strings

void Group::write_strings(const std::string& name, const std::vector<std::string>& v) const {
  quiet();
  require_open(id_, path_);
  std::string where = object_path(id_, name);
  size_t width = 1;
  for (const auto& s : v) {
    check_no_nul(s, path_ + ": dataset '" + where + "'");
    width = std::max(width, s.size());
  }
  if (has(name)) throw std::runtime_error(path_ + ": dataset '" + where + "' already exists");
  Id type = fixed_string_type(width);
  hsize_t dims[1] = {v.size()};
  Id space(H5Screate_simple(1, dims, nullptr));
  Id dcpl = dataset_plist({dims[0]}, width);
  Id lcpl = intermediate_lcpl();
  Id dset(
      H5Dcreate2(id_, name.c_str(), type.get(), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT));
  if (!dset.ok()) fail_write(path_, "cannot create dataset '" + where + "'");
  std::vector<char> buf(v.size() * width, '\0');
  for (size_t i = 0; i < v.size(); ++i)
    std::memcpy(buf.data() + i * width, v[i].data(), v[i].size());
  if (!v.empty() && H5Dwrite(dset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    fail_write(path_, "cannot write dataset '" + where + "'");
}

void Group::write_string(const std::string& name, const std::string& text) const {
  quiet();
  require_open(id_, path_);
  std::string where = object_path(id_, name);
  check_no_nul(text, path_ + ": dataset '" + where + "'");
  if (has(name)) throw std::runtime_error(path_ + ": dataset '" + where + "' already exists");
  // Small text: a compact scalar; large text (a scalar cannot be chunked): one element of a
  // chunked 1-D dataset, so that it is checksummed too. Readers accept both.
  Id type = fixed_string_type(text.size());
  bool small = text.size() <= kCompactBytes;
  hsize_t one = 1;
  Id space(small ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &one, nullptr));
  Id dcpl = small ? dataset_plist({}, text.size()) : dataset_plist({1}, text.size());
  Id lcpl = intermediate_lcpl();
  Id dset(
      H5Dcreate2(id_, name.c_str(), type.get(), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT));
  if (!dset.ok()) fail_write(path_, "cannot create dataset '" + where + "'");
  std::string buf = text;
  buf.resize(std::max<size_t>(text.size(), 1), '\0');
  if (H5Dwrite(dset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    fail_write(path_, "cannot write dataset '" + where + "'");
}

namespace {
std::vector<std::string> read_string_dataset(const Group& g, hid_t gid, const std::string& name,
                                             bool scalar) {
  quiet();
  require_open(gid, g.path());
  const std::string& file = g.path();
  OpenDataset d = open_dataset(g, gid, name);
  if (H5Tget_class(d.type.get()) != H5T_STRING)
    throw InputError(file + ": dataset '" + d.where + "' has type " + describe_type(d.type.get()) +
                     ", expected string");
  size_t count = 1;
  if (scalar) {
    if (!(d.dims.empty() || (d.dims.size() == 1 && d.dims[0] == 1)))
      throw InputError(file + ": dataset '" + d.where + "' is " + shape_text(d.dims) +
                       ", expected a single string");
  } else {
    if (d.dims.size() != 1)
      throw InputError(file + ": dataset '" + d.where + "' is " + shape_text(d.dims) +
                       ", expected a 1-D array of strings");
    count = size_t(d.dims[0]);
  }
  if (H5Tis_variable_str(d.type.get()) <= 0)
    check_storage(file, d, count, H5Tget_size(d.type.get()));
  std::vector<std::string> out;
  hid_t dset = d.dset.get();
  bool ok = read_string_elements(
      d.type.get(), d.space.get(), count,
      [dset](hid_t mem, void* buf) {
        return H5Dread(dset, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
      },
      out);
  if (!ok)
    throw InputError(file + ": cannot read dataset '" + d.where +
                     "' (truncated or corrupt: " + h5_detail() + ")");
  return out;
}
}  // namespace

std::string Group::read_string(const std::string& name) const {
  return read_string_dataset(*this, id_, name, true).at(0);
}
std::vector<std::string> Group::read_strings(const std::string& name) const {
  return read_string_dataset(*this, id_, name, false);
}

// --- attributes

namespace {
void write_attr(const Group& g, hid_t gid, const std::string& name, hid_t ftype, hid_t mtype,
                const void* data) {
  quiet();
  require_open(gid, g.path());
  std::string where = object_path(gid, name);
  if (H5Aexists(gid, name.c_str()) > 0 && H5Adelete(gid, name.c_str()) < 0)
    fail_write(g.path(), "cannot replace attribute '" + where + "'");
  H5Eclear2(H5E_DEFAULT);
  Id space(H5Screate(H5S_SCALAR));
  Id attr(H5Acreate2(gid, name.c_str(), ftype, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.ok()) fail_write(g.path(), "cannot create attribute '" + where + "'");
  if (H5Awrite(attr.get(), mtype, data) < 0)
    fail_write(g.path(), "cannot write attribute '" + where + "'");
}

struct OpenAttr {
  Id attr, type, space;
  std::string where;
};

OpenAttr open_attr(const Group& g, hid_t gid, const std::string& name) {
  quiet();
  require_open(gid, g.path());
  OpenAttr a;
  a.where = object_path(gid, name);
  htri_t e = H5Aexists(gid, name.c_str());
  if (e < 0)
    throw InputError(g.path() + ": cannot read attribute '" + a.where +
                     "' (truncated or corrupt: " + h5_detail() + ")");
  if (e == 0) throw InputError(g.path() + ": missing attribute '" + a.where + "'");
  a.attr = Id(H5Aopen(gid, name.c_str(), H5P_DEFAULT));
  if (a.attr.ok()) {
    a.type = Id(H5Aget_type(a.attr.get()));
    a.space = Id(H5Aget_space(a.attr.get()));
  }
  if (!a.attr.ok() || !a.type.ok() || !a.space.ok())
    throw InputError(g.path() + ": cannot open attribute '" + a.where +
                     "' (truncated or corrupt: " + h5_detail() + ")");
  if (H5Sget_simple_extent_npoints(a.space.get()) != 1)
    throw InputError(g.path() + ": attribute '" + a.where + "' is not a single value");
  return a;
}

[[noreturn]] void attr_type_error(const Group& g, const OpenAttr& a, const char* expected) {
  throw InputError(g.path() + ": attribute '" + a.where + "' has type " +
                   describe_type(a.type.get()) + ", expected " + expected);
}
}  // namespace

void Group::set_attr(const std::string& name, double v) const {
  write_attr(*this, id_, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v);
}
void Group::set_attr(const std::string& name, int64_t v) const {
  write_attr(*this, id_, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v);
}
void Group::set_attr(const std::string& name, const std::string& v) const {
  check_no_nul(v, path_ + ": attribute '" + object_path(id_, name) + "'");
  Id type = fixed_string_type(v.size());
  std::string buf = v;
  buf.resize(std::max<size_t>(v.size(), 1), '\0');
  write_attr(*this, id_, name, type.get(), type.get(), buf.data());
}

bool Group::has_attr(const std::string& name) const {
  quiet();
  require_open(id_, path_);
  htri_t e = H5Aexists(id_, name.c_str());
  H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

double Group::attr_double(const std::string& name) const {
  OpenAttr a = open_attr(*this, id_, name);
  if (H5Tget_class(a.type.get()) != H5T_FLOAT) attr_type_error(*this, a, "a floating-point number");
  double v = 0;
  if (H5Aread(a.attr.get(), H5T_NATIVE_DOUBLE, &v) < 0)
    throw InputError(path_ + ": cannot read attribute '" + a.where + "': " + h5_detail());
  return v;
}

int64_t Group::attr_int(const std::string& name) const {
  OpenAttr a = open_attr(*this, id_, name);
  if (H5Tget_class(a.type.get()) != H5T_INTEGER) attr_type_error(*this, a, "an integer");
  if (H5Tget_sign(a.type.get()) == H5T_SGN_NONE && H5Tget_size(a.type.get()) >= 8) {
    uint64_t u = 0;
    if (H5Aread(a.attr.get(), H5T_NATIVE_UINT64, &u) < 0)
      throw InputError(path_ + ": cannot read attribute '" + a.where + "': " + h5_detail());
    if (u > uint64_t(std::numeric_limits<int64_t>::max()))
      throw InputError(path_ + ": attribute '" + a.where + "' exceeds the int64 range");
    return int64_t(u);
  }
  int64_t v = 0;
  if (H5Aread(a.attr.get(), H5T_NATIVE_INT64, &v) < 0)
    throw InputError(path_ + ": cannot read attribute '" + a.where + "': " + h5_detail());
  return v;
}

std::string Group::attr_string(const std::string& name) const {
  OpenAttr a = open_attr(*this, id_, name);
  if (H5Tget_class(a.type.get()) != H5T_STRING) attr_type_error(*this, a, "a string");
  std::vector<std::string> out;
  hid_t attr = a.attr.get();
  if (!read_string_elements(
          a.type.get(), a.space.get(), 1,
          [attr](hid_t mem, void* buf) { return H5Aread(attr, mem, buf); }, out))
    throw InputError(path_ + ": cannot read attribute '" + a.where + "': " + h5_detail());
  return out.at(0);
}

// ---------------------------------------------------------------------------------------------
// File

namespace {
Id file_access_plist() {
  Id fapl(H5Pcreate(H5P_FILE_ACCESS));
  // The HDF5 1.8 object format: checksummed superblock and object headers, and attributes
  // larger than 64 KiB; readable by HDF5 >= 1.8.
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
  // Outputs go to unique temporary files (AtomicOutput) and are never written in place, so
  // HDF5's advisory locks protect nothing here, and they fail on some network filesystems.
  H5Pset_file_locking(fapl.get(), 0, 1);
  return fapl;
}
}  // namespace

File::~File() {
  if (id_ >= 0) {
    quiet();
    H5Fclose(id_);
    H5Eclear2(H5E_DEFAULT);
    id_ = -1;
  }
}

File File::create(const std::string& path) {
  quiet();
  Id fapl = file_access_plist();
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (id < 0) throw std::runtime_error(path + ": cannot create HDF5 file: " + h5_detail());
  File f;
  f.id_ = id;
  f.path_ = path;
  return f;
}

File File::open(const std::string& path, const std::string& format, int64_t version) {
  quiet();
  // A missing file, a folder or a FIFO is refused before HDF5 opens it (a FIFO would block).
  check_input_file(path, format + " file");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path + ": cannot open: " + std::strerror(errno));
  if (is_atomic_output_temporary(path))
    throw InputError(path +
                     ": a temporary file of an interrupted writer (never published; "
                     "safe to delete)");
  if (st.st_size == 0) throw InputError(path + ": empty file (truncated or never written)");
  htri_t is = H5Fis_hdf5(path.c_str());
  if (is < 0) throw InputError(path + ": cannot read the file: " + h5_detail());
  if (is == 0)
    throw InputError(path + ": not an HDF5 file (so not an ebcs '" + format +
                     "' file), or truncated before the HDF5 signature");
  Id fapl = file_access_plist();
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get());
  if (id < 0) throw InputError(path + ": truncated or corrupt HDF5 file (" + h5_detail() + ")");
  File f;
  f.id_ = id;
  f.path_ = path;
  if (!f.has_attr("format"))
    throw InputError(path + ": not an ebcs file (no root attribute 'format'; expected '" + format +
                     "')");
  std::string found;
  try {
    found = f.attr_string("format");
  } catch (const InputError&) {
    throw InputError(path + ": not an ebcs file (root attribute 'format' is not a string)");
  }
  if (found != format)
    throw InputError(path + ": foreign format '" + found + "' (expected '" + format + "')");
  if (!f.has_attr("format_version"))
    throw InputError(path + ": not an ebcs file (no root attribute 'format_version')");
  int64_t v = f.attr_int("format_version");
  if (v < version)
    throw InputError(path + ": format version " + std::to_string(v) + " is older than supported " +
                     std::to_string(version) + " ('" + format +
                     "'); rerun the stage that wrote it");
  if (v > version)
    throw InputError(path + ": format version " + std::to_string(v) + " is newer than supported " +
                     std::to_string(version) + " ('" + format +
                     "'); it was written by a newer ebcs");
  bool complete = false;
  if (f.has_attr("complete")) {
    try {
      complete = f.attr_int("complete") == 1;
    } catch (const InputError&) {}
  }
  if (!complete) throw InputError(path + ": incomplete file (the writing stage was interrupted)");
  return f;
}

void File::set_format(const std::string& format, int64_t version) const {
  set_attr("format", format);
  set_attr("format_version", version);
}

void File::mark_complete() const { set_attr("complete", int64_t(1)); }

void File::flush() const {
  quiet();
  require_open(id_, path_);
  if (H5Fflush(id_, H5F_SCOPE_GLOBAL) < 0) fail_write(path_, "cannot flush");
}

void File::close() {
  if (id_ < 0) return;
  quiet();
  hid_t id = std::exchange(id_, -1);
  unsigned intent = 0;
  bool writable = H5Fget_intent(id, &intent) >= 0 && (intent & H5F_ACC_RDWR);
  // Flush first: with groups of this file still open, H5Fclose only drops the file's handle
  // and the data would reach the disk later, after the caller's commit().
  bool flushed = !writable || H5Fflush(id, H5F_SCOPE_GLOBAL) >= 0;
  std::string detail = flushed ? "" : h5_detail();
  bool closed = H5Fclose(id) >= 0;
  if (!closed && detail.empty()) detail = h5_detail();
  H5Eclear2(H5E_DEFAULT);
  if (!flushed || !closed) throw std::runtime_error(path_ + ": cannot write/close: " + detail);
}

}  // namespace ebcs::h5
