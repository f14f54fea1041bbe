#pragma once
// Outputs are written to a temporary file in the destination's folder, fsync'd and renamed
// over the destination only on commit(): an interrupted stage never leaves a file that looks
// complete, and an older file at the destination survives until the new one is whole.
// Temporary names are ".<name>.tmp.<host>.<pid>.<random>"; a new output to the same path
// removes those of this host whose writer process no longer exists (killed mid-write).
#include <string>

namespace ebcs {

// True when `path` names a temporary file of an AtomicOutput (".<name>.tmp.<host>.<pid>.<16
// hex>"): what a writer that was killed before its rename leaves. Such a file may even be
// complete, but it was never published, so readers refuse it (h5::File::open).
bool is_atomic_output_temporary(const std::string& path);

class AtomicOutput {
 public:
  explicit AtomicOutput(std::string final_path);
  ~AtomicOutput();  // removes the temporary file unless committed
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::string& temp_path() const { return temp_; }
  const std::string& final_path() const { return final_; }
  // fsync the temporary file, rename it over the final path, fsync the folder.
  void commit();

 private:
  std::string final_;
  std::string temp_;
  bool committed_ = false;
};

// Convenience for small text outputs (summary.json, cages.csv).
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace ebcs
