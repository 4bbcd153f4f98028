// libFuzzer harness: the nesting bound. A document the scan lets through must be safe to copy
// and dump (the recursive uses), and the scan must agree with the parser about depth.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "solver/json/json_depth.hpp"

namespace {

int depthOf(const nlohmann::json& v) {
  int deepest = 0;
  if (v.is_array() || v.is_object()) {
    for (const auto& item : v) deepest = std::max(deepest, depthOf(item));
    return deepest + 1;
  }
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr int kDepth = 8;  // small, so the fuzzer reaches the bound
  try {
    const nlohmann::json doc = pitwall::parseJsonWithinDepth(text, kDepth);
    const nlohmann::json copy = doc;
    (void)copy.dump();
    if (depthOf(doc) > kDepth) std::abort();  // the scan let a deeper document through
  } catch (const pitwall::JsonTooDeep&) {
  } catch (const nlohmann::json::exception&) {
  }
  return 0;
}
