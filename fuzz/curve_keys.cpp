// libFuzzer target for the CURVE key files a user names (`--curve-secret`, `--curve-server`,
// `--curve-allow`; stream::CurveKeys, docs/deploy.md "Key files"). Byte 0 picks the parser:
//   0 -> parseSecret (a NAME.key), 1 -> parsePublic (a NAME.pub), 2 -> parseAllowList;
// the rest is the file's text. base::FileError ("FILE: reason") is the expected answer to bad
// input; any other exception, crash, hang or sanitizer report is a bug. What a parser accepts must
// be keys (40 Z85 characters that decode), and a key pair's halves must match.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "aspace/base/FileError.h"
#include "aspace/stream/CurveKeys.h"

using aspace::stream::CurveKeys;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::string path = "fuzz.key";
  try {
    switch (data[0] % 3) {
      case 0: {
        const auto pair = CurveKeys::parseSecret(text, path);
        if (!CurveKeys::isKey(pair.secret_key) || CurveKeys::publicOf(pair.secret_key) != pair.public_key) std::abort();
        break;
      }
      case 1:
        if (!CurveKeys::isKey(CurveKeys::parsePublic(text, path))) std::abort();
        break;
      default:
        for (const auto& key : CurveKeys::parseAllowList(text, path))
          if (!CurveKeys::isKey(key)) std::abort();
    }
  } catch (const aspace::base::FileError&) {
  }
  return 0;
}
