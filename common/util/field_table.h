#pragma once
// A record's fields, declared once (issue 30): each field's name, member, the rule a reader
// checks, and how a report shows it. The stage file writer and reader (common/io/
// record_columns.h), summary.json, cages.csv, the printed tables and the Python dicts all walk
// the same table, so a field added to a record is added in one place and appears everywhere or
// nowhere. The tables themselves live beside their records (common/cages/cage_fields.h,
// common/verify/verified_cage_fields.h).
//
// A field's type says how it is stored and shown (ColumnTraits): a number is one column; a
// type made of several numbers (Pose: x, y, theta) specialises ColumnTraits where it is
// declared.
#include <cstdint>
#include <cstdio>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/util/json_number.h"

namespace ebcs {

// What a reader accepts of a field's values (NaN never). Cross-field rules (an index below
// another table's size, a consistency between two fields) stay with the reader that knows them.
enum class FieldRule : uint8_t {
  kAny,          // any value of the type (strings, signed events)
  kFinite,       // finite
  kFiniteOrInf,  // finite or +inf (levels, energies that may be complete)
  kNonNegative,  // finite and >= 0 (volumes, seconds, lengths)
  kEnergy,       // >= 0 or +inf (a listed cage's escape energy)
  kIndex,        // an index: >= 0
  kFlag,         // 0 or 1
  kPose,         // x and y finite, theta in [0, 2 pi)
};

// How the printed table shows a column: header, width, and printf conversion ('g' and 'f' with
// a precision, 'd' for integers, 's' for a flag as yes / no). A null header: not printed.
struct TableColumn {
  const char* header = nullptr;
  int width = 0;
  int precision = 0;
  char conversion = 'g';
};

template <class Record, class T>
struct Field {
  const char* name;  // the dataset's name in the stage file, and the report column's
  T Record::*member;
  FieldRule rule;
  bool reported;      // in summary.json, cages.csv and the Python records' report columns
  TableColumn table;  // in the printed table (a multi-column type gives its own)
};

template <class Record, class T>
constexpr Field<Record, T> field(const char* name, T Record::*member, FieldRule rule,
                                 bool reported = false, TableColumn table = {}) {
  return {name, member, rule, reported, table};
}

// Calls f(field) for each field of a table (a std::tuple of Fields), in the table's order.
template <class Table, class F>
void for_each_field(const Table& table, F&& f) {
  std::apply([&](const auto&... fields) { (f(fields), ...); }, table);
}

// The storage and report columns of a field type. The primary template covers numbers, flags
// and strings; Stored is the element type of the stage file's dataset.
template <class T, class Enable = void>
struct ColumnTraits;

template <class T>
struct ColumnTraits<T, std::enable_if_t<std::is_arithmetic_v<T>>> {
  using Stored = std::conditional_t<std::is_same_v<T, bool>, uint8_t, T>;
  static constexpr size_t width = 1;
  static void append(std::vector<Stored>& column, const T& v) { column.push_back(Stored(v)); }
  static T at(const std::vector<Stored>& column, size_t row) {
    if constexpr (std::is_same_v<T, bool>)
      return column[row] != 0;
    else
      return column[row];
  }
  template <class Sink>
  static void report(Sink& sink, const char* name, const TableColumn& table, const T& v) {
    sink(name, table, v);
  }
};

template <>
struct ColumnTraits<std::string> {
  using Stored = std::string;
  static constexpr size_t width = 1;
  static void append(std::vector<Stored>& column, const std::string& v) { column.push_back(v); }
  static std::string at(const std::vector<Stored>& column, size_t row) { return column[row]; }
  template <class Sink>
  static void report(Sink& sink, const char* name, const TableColumn& table,
                     const std::string& v) {
    sink(name, table, v);
  }
};

// Walks a record's fields in the table's order (the reported ones only, or all: the Python
// dicts): sink(name, table_column, value) for each column, value a number, a bool or a string.
template <class Table, class Record, class Sink>
void walk_fields(const Table& table, const Record& record, bool reported_only, Sink&& sink) {
  for_each_field(table, [&](const auto& f) {
    if (reported_only && !f.reported) return;
    using T = std::decay_t<decltype(record.*(f.member))>;
    ColumnTraits<T>::report(sink, f.name, f.table, record.*(f.member));
  });
}
template <class Table, class Record, class Sink>
void report_fields(const Table& table, const Record& record, Sink&& sink) {
  walk_fields(table, record, true, sink);
}
template <class Table, class Record, class Sink>
void all_fields(const Table& table, const Record& record, Sink&& sink) {
  walk_fields(table, record, false, sink);
}

// The report column names, in order (the CSV header, the Python dtype).
template <class Record, class Table>
std::vector<std::string> report_column_names(const Table& table) {
  std::vector<std::string> names;
  report_fields(table, Record{}, [&](const char* name, const TableColumn&, const auto&) {
    names.push_back(name);
  });
  return names;
}

// Sinks for the three text reports. summary.json and verify.json: numbers as json_number.
struct JsonSink {
  Json& out;
  template <class V>
  void operator()(const char* name, const TableColumn&, const V& v) {
    if constexpr (std::is_floating_point_v<V>)
      out[name] = json_number(v);
    else
      out[name] = v;
  }
};

// cages.csv: numbers as number_text, flags 1 / 0, each value after a comma.
struct CsvSink {
  std::string& out;
  template <class V>
  void operator()(const char*, const TableColumn&, const V& v) {
    out += ',';
    if constexpr (std::is_same_v<V, bool>)
      out += v ? "1" : "0";
    else if constexpr (std::is_floating_point_v<V>)
      out += number_text(v);
    else if constexpr (std::is_integral_v<V>)
      out += std::to_string(v);
    else
      out += v;
  }
};

// The printed table: the columns with a header, each after one space. With header = true the
// headers (right-aligned to the width), else the values.
struct TableSink {
  std::string& out;
  bool header = false;
  template <class V>
  void operator()(const char*, const TableColumn& c, const V& v) {
    if (!c.header) return;
    char buf[64];
    if (header) {
      std::snprintf(buf, sizeof buf, " %*s", c.width, c.header);
    } else if constexpr (std::is_same_v<V, bool>) {
      std::snprintf(buf, sizeof buf, " %*s", c.width, v ? "yes" : "no");
    } else if constexpr (std::is_floating_point_v<V>) {
      if (c.conversion == 'f')
        std::snprintf(buf, sizeof buf, " %*.*f", c.width, c.precision, double(v));
      else
        std::snprintf(buf, sizeof buf, " %*.*g", c.width, c.precision, double(v));
    } else if constexpr (std::is_integral_v<V>) {
      std::snprintf(buf, sizeof buf, " %*lld", c.width, (long long)v);
    } else {
      std::snprintf(buf, sizeof buf, " %*s", c.width, std::string(v).c_str());
    }
    out += buf;
  }
};

}  // namespace ebcs
