#pragma once
// The one error type of parameter validation in models/: what is wrong with
// a parameter struct, as the key that names it (relative to the section the
// struct is read from, the file's own spelling and unit: "hull.beam_m") and
// why. The config readers prefix the file and line; validate() functions
// return std::optional<ParamError> (empty = valid) and are called once,
// where the parameters are loaded, never on a periodic path.
#include <optional>
#include <string>

namespace hsim::common {

struct ParamError {
  std::string key;  // may be empty when the reason names several keys
  std::string reason;
  // "key: reason" (or the reason alone without a key).
  std::string text() const { return key.empty() ? reason : key + ": " + reason; }
  // The same error one section further out: "rao" + "heave: ..." = "rao.heave: ...".
  ParamError within(const std::string& section) const { return {key.empty() ? section : section + "." + key, reason}; }
};

using Validation = std::optional<ParamError>;

}  // namespace hsim::common
