#include "common/persistence/persistence_engine.h"

#include <stdexcept>

namespace ebcs {
namespace detail {
// Defined in engine_union_find.cpp and engine_phat.cpp.
std::unique_ptr<PersistenceEngine> make_union_find_engine();
std::unique_ptr<PersistenceEngine> make_phat_engine();
}  // namespace detail

std::unique_ptr<PersistenceEngine> make_persistence_engine(const std::string& name) {
  if (name == "union-find") return detail::make_union_find_engine();
  if (name == "phat") return detail::make_phat_engine();
  throw std::invalid_argument("unknown persistence engine '" + name +
                              "' (known engines: union-find, phat)");
}

}  // namespace ebcs
