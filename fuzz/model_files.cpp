// libFuzzer target for the two user-supplied files that are not recordings. Byte 0 picks the parser:
//   even -> model::ModelFile::decode (the .aspace model file, then OnlineModel::fromActionModel on
//           what it accepts, as `aspace online` would), odd -> acquisition::MarkerSetFile::parse,
//           and the input's lines as a recording's labels: LabelNormaliser and every preset's
//           scoring (MarkerSetCatalog::rank), and the parsed set bound to them.
//   Bit 1 of byte 0 (model files): seal the input first — its length field and checksum trailer
//   rewritten to match — so mutations reach the parser and the content checks behind the checksum.
// ModelFileError / ReadError / std::invalid_argument (a model the online stage cannot use) are the
// expected answers to bad input; any other exception, crash, hang or sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <algorithm>
#include <vector>

#include "aspace/acquisition/MarkerSetFile.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/analysis/LabelNormaliser.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/base/Crc32c.h"
#include "aspace/model/ModelFile.h"
#include "aspace/analysis/OnlineModel.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  if (data[0] % 2 == 0) {
    std::string file(bytes);
    if ((data[0] & 2) && file.size() >= 16) {
      std::string payload = file.substr(16);
      if (payload.size() >= 6 && payload.compare(payload.size() - 6, 2, "\xB5\x01") == 0) payload.resize(payload.size() - 6);
      const std::uint32_t crc = aspace::base::Crc32c::of(payload);
      payload += "\xB5\x01";
      for (int b = 0; b < 4; ++b) payload.push_back(static_cast<char>((crc >> (8 * b)) & 0xff));
      file.resize(8);
      for (int b = 0; b < 8; ++b) file.push_back(static_cast<char>((std::uint64_t(payload.size()) >> (8 * b)) & 0xff));
      file += payload;
    }
    aspace::analysis::ActionModel model;
    try {
      model = aspace::model::ModelFile::decode(file, "fuzz.aspace");
    } catch (const aspace::model::ModelFileError&) {
      return 0;
    }
    try {
      (void)aspace::analysis::OnlineModel::fromActionModel(model);
    } catch (const std::invalid_argument&) {
    }
  } else {
    std::vector<std::string> labels;
    for (std::size_t at = 0; at <= bytes.size() && labels.size() < 256;) {
      const std::size_t end = std::min(bytes.find('\n', at), bytes.size());
      labels.emplace_back(bytes.substr(at, end - at));
      (void)aspace::analysis::LabelNormaliser::parse(labels.back());
      at = end + 1;
    }
    const aspace::analysis::LabelIndex index(labels);
    (void)aspace::analysis::MarkerSetCatalog::rank(index);
    try {
      const auto set = aspace::acquisition::MarkerSetFile::parse(bytes, "fuzz.json");
      (void)set.bind(index);
    } catch (const aspace::acquisition::ReadError&) {
    }
  }
  return 0;
}
