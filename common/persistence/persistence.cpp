#include "common/persistence/persistence.h"

#include "common/util/errors.h"

namespace ebcs {

PersistenceCheck parse_persistence_engine(const std::string& name) {
  if (name == "union-find") return PersistenceCheck::kNone;
  if (name == "phat") return PersistenceCheck::kPhat;
  throw UsageError("--engine must be union-find or phat, got '" + name + "'");
}

const char* persistence_engine_name(PersistenceCheck check) {
  return check == PersistenceCheck::kPhat ? "phat" : "union-find";
}

}  // namespace ebcs
