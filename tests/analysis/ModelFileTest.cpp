// Model-file tests live in tests/analysis (tests/model is not a test binary of its own).
#include "aspace/model/ModelFile.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "analysis/SyntheticGait.h"
#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/base/Crc32c.h"
#include "common/ModelFileBytes.h"
#include "aspace/model.pb.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::analysis::ActionModel;
using aspace::model::ModelFile;
using aspace::model::ModelFileError;

namespace {
ActionModel trained() {
  aspace::testing::SyntheticGait gait;
  auto strides = gait.strides(8);
  strides[2].valid.setConstant(false);
  strides[2].source = "walk_02.c3d";
  aspace::analysis::ActionModelTrainer::Options options;
  options.variant = "lower-body-16";
  for (int d = 0; d < 16; ++d) options.dimensionNames.push_back("dim" + std::to_string(d));
  aspace::analysis::ActionModelTrainer trainer(options);
  trainer.compute(strides);
  EXPECT_EQ(trainer.info(), aspace::analysis::ActionModelTrainer::Status::Ok) << trainer.message();
  return trainer.model();
}
bool bitEqual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}
bool bitEqual(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }
std::string wrap(const aspace::proto::ActionModelFile& f, bool checksum = true) {
  return aspace::testing::modelFileBytes(f, checksum);
}
std::string expectError(const std::string& bytes) {
  try {
    ModelFile::decode(bytes, "bad.aspm");
  } catch (const ModelFileError& e) {
    EXPECT_EQ(e.file(), "bad.aspm");
    return e.reason();
  }
  ADD_FAILURE() << "no error";
  return {};
}
}  // namespace

TEST(ModelFile, RoundTripIsBitIdentical) {
  const ActionModel model = trained();
  const std::string path = ::testing::TempDir() + "/roundtrip.aspm";
  ModelFile::save(model, path);
  const ActionModel back = ModelFile::load(path);
  EXPECT_EQ(back.variant, "lower-body-16");
  EXPECT_EQ(back.dimensionNames, model.dimensionNames);
  EXPECT_TRUE(bitEqual(back.mean, model.mean));
  EXPECT_TRUE(bitEqual(back.eigenvectors, model.eigenvectors));
  EXPECT_TRUE(bitEqual(back.eigenvalues, model.eigenvalues));
  EXPECT_EQ(back.m, model.m);
  EXPECT_TRUE(bitEqual(back.varianceThreshold, model.varianceThreshold));
  EXPECT_EQ(back.postureCount, model.postureCount);
  ASSERT_EQ(back.keyFrameCount(), model.keyFrameCount());
  for (int k = 0; k < model.keyFrameCount(); ++k) {
    EXPECT_TRUE(bitEqual(back.keyFrames[k].p, model.keyFrames[k].p));
    EXPECT_TRUE(bitEqual(back.keyFrames[k].arc, model.keyFrames[k].arc));
    EXPECT_TRUE(bitEqual(back.keyFrames[k].coords, model.keyFrames[k].coords));
    EXPECT_TRUE(bitEqual(back.keyFrames[k].gaitCyclePercent, model.keyFrames[k].gaitCyclePercent));
    EXPECT_TRUE(bitEqual(back.keyFrames[k].gaitCycleSpreadPercent, model.keyFrames[k].gaitCycleSpreadPercent));
  }
  EXPECT_TRUE(bitEqual(back.keyFrameRule.minProminence, model.keyFrameRule.minProminence));
  EXPECT_TRUE(bitEqual(back.keyFrameRule.minSeparation, model.keyFrameRule.minSeparation));
  EXPECT_EQ(back.keyFrameRule.minKeyFrames, model.keyFrameRule.minKeyFrames);
  EXPECT_TRUE(bitEqual(back.meanManifold, model.meanManifold));
  EXPECT_TRUE(bitEqual(back.mahalanobisProfile, model.mahalanobisProfile));
  EXPECT_EQ(back.files, model.files);
  EXPECT_EQ(back.stridesUsed, 7);
  ASSERT_EQ(back.skipped.size(), 1u);
  EXPECT_EQ(back.skipped[0].index, 2);
  EXPECT_EQ(back.skipped[0].source, "walk_02.c3d");
  EXPECT_EQ(back.skipped[0].reason, model.skipped[0].reason);
  // The loaded model rebuilds its aSpace and p-action.
  EXPECT_EQ(back.aspace().info(), aspace::analysis::ASpace::Status::Ok);
  EXPECT_EQ(back.pAction().info(), aspace::analysis::PAction::Status::Ok);
  // Encoding is deterministic: encode(load(file)) == file.
  EXPECT_EQ(ModelFile::encode(back), ModelFile::encode(model));
}

// Model file 1.6: the stability of `train --bootstrap` round-trips; a model without it reads as "not
// measured"; a stability block whose key-frames do not match the model's is refused, naming the field.
TEST(ModelFile, StabilityRoundTripsAndMismatchIsRefused) {
  ActionModel model = trained();
  EXPECT_EQ(ModelFile::decode(ModelFile::encode(model), "m.aspm").stability.resamples, 0);
  model.stability.resamples = 3;
  model.stability.m = {7, 8, 7};
  model.stability.keyFrameCounts = {6, 5, 6};
  model.stability.explainedVariance = {0.9513, 0.9601, 0.9522};
  for (int k = 0; k < model.keyFrameCount(); ++k) model.stability.keyFrames.push_back({k == 0 ? 2.0 / 3.0 : 1.0, 10.0 * k - 1.5, 10.0 * k + 1.25});
  model.stability.unmatchedKeyFrames = 2;
  const ActionModel back = ModelFile::decode(ModelFile::encode(model), "m.aspm");
  EXPECT_EQ(back.stability.resamples, 3);
  EXPECT_EQ(back.stability.m, model.stability.m);
  EXPECT_EQ(back.stability.keyFrameCounts, model.stability.keyFrameCounts);
  EXPECT_EQ(back.stability.explainedVariance, model.stability.explainedVariance);
  ASSERT_EQ(back.stability.keyFrames.size(), model.stability.keyFrames.size());
  EXPECT_TRUE(bitEqual(back.stability.keyFrames[0].presence, 2.0 / 3.0));
  EXPECT_EQ(back.stability.keyFrames[1].highPercent, 11.25);
  EXPECT_EQ(back.stability.unmatchedKeyFrames, 2);
  EXPECT_EQ(ModelFile::encode(back), ModelFile::encode(model));
  EXPECT_EQ(back.stability.minPresence, 0.0);  // no rule applied: every key-frame kept
  EXPECT_TRUE(back.stability.dropped.empty());
  EXPECT_TRUE(back.stability.detectedIndex().empty());
  {  // 1.7: the presence rule and what it dropped
    ActionModel ruled = model;
    ruled.stability.minPresence = 0.8;
    ruled.stability.dropped = {{1, 0.3125, 31.5, {0.625, 27.0, 36.5}}};
    const ActionModel r = ModelFile::decode(ModelFile::encode(ruled), "ruled.aspm");
    EXPECT_EQ(r.stability.minPresence, 0.8);
    ASSERT_EQ(r.stability.dropped.size(), 1u);
    EXPECT_EQ(r.stability.dropped[0].detectedIndex, 1);
    EXPECT_EQ(r.stability.dropped[0].p, 0.3125);
    EXPECT_EQ(r.stability.dropped[0].gaitCyclePercent, 31.5);
    EXPECT_EQ(r.stability.dropped[0].stability.presence, 0.625);
    EXPECT_EQ(r.stability.dropped[0].stability.highPercent, 36.5);
    std::vector<int> expected = {0};
    for (int k = 2; k <= model.keyFrameCount(); ++k) expected.push_back(k);
    EXPECT_EQ(r.stability.detectedIndex(), expected);
    EXPECT_EQ(ModelFile::encode(r), ModelFile::encode(ruled));
    ruled.stability.dropped.push_back({1, 0.5, 50.0, {0.5, 45.0, 55.0}});  // index given twice
    EXPECT_THROW(ModelFile::decode(ModelFile::encode(ruled), "twice.aspm"), ModelFileError);
    ruled.stability.dropped.pop_back();
    ruled.stability.minPresence = 0.0;  // dropped without a rule
    EXPECT_THROW(ModelFile::decode(ModelFile::encode(ruled), "norule.aspm"), ModelFileError);
  }
  model.stability.keyFrames.pop_back();
  try {
    ModelFile::decode(ModelFile::encode(model), "short.aspm");
    FAIL() << "expected ModelFileError";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("short.aspm"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stability.key_frames"), std::string::npos) << e.what();
  }
}

TEST(ModelFile, HeelPeaksRoundTripAndOlderFilesHaveNone) {
  ActionModel model = trained();
  // Synthetic strides carry no heel peaks: the model says "unknown" and so does its file.
  EXPECT_FALSE(model.rightHeelPeak.known());
  EXPECT_FALSE(ModelFile::decode(ModelFile::encode(model), "m.aspm").rightHeelPeak.known());
  model.rightHeelPeak = {0.95204087342852961, 0.0091, 43};
  model.leftHeelPeak = {0.45967875920072149, 0.0112, 42};
  const ActionModel back = ModelFile::decode(ModelFile::encode(model), "m.aspm");
  EXPECT_TRUE(bitEqual(back.rightHeelPeak.phase, model.rightHeelPeak.phase));
  EXPECT_TRUE(bitEqual(back.rightHeelPeak.sd, model.rightHeelPeak.sd));
  EXPECT_EQ(back.rightHeelPeak.strides, 43);
  EXPECT_TRUE(bitEqual(back.leftHeelPeak.phase, model.leftHeelPeak.phase));
  EXPECT_EQ(back.leftHeelPeak.strides, 42);
  // Heel troughs (1.3): a file with peaks but no troughs (as 1.2 wrote them) reads as "unknown".
  EXPECT_FALSE(back.rightHeelTrough.known());
  EXPECT_FALSE(back.leftHeelTrough.known());
  model.rightHeelTrough = {0.5670771530550571, 0.0089, 43};
  model.leftHeelTrough = {0.07113213640261691, 0.0105, 41};
  const ActionModel with_troughs = ModelFile::decode(ModelFile::encode(model), "m.aspm");
  EXPECT_TRUE(bitEqual(with_troughs.rightHeelTrough.phase, model.rightHeelTrough.phase));
  EXPECT_TRUE(bitEqual(with_troughs.leftHeelTrough.sd, model.leftHeelTrough.sd));
  EXPECT_EQ(with_troughs.leftHeelTrough.strides, 41);
  EXPECT_TRUE(bitEqual(with_troughs.rightHeelPeak.phase, model.rightHeelPeak.phase));
}

TEST(ModelFile, ClearErrors) {
  const std::string good = ModelFile::encode(trained());
  EXPECT_EQ(expectError("MTrk\x01\x02 this is a MIDI file, not a model"),
            "not an aspace model file (expected magic \"ASPCMODL\" in the first 8 bytes)");
  EXPECT_EQ(expectError(""), "not an aspace model file (expected magic \"ASPCMODL\" in the first 8 bytes)");
  EXPECT_EQ(expectError(good.substr(0, 12)), "truncated: header needs 16 bytes, file has 12");
  const std::size_t payload = good.size() - 16;
  EXPECT_EQ(expectError(good.substr(0, good.size() - 100)),
            "truncated: header announces " + std::to_string(payload) + " payload bytes, file has " +
                std::to_string(payload - 100));
  EXPECT_EQ(expectError(good + "xx"), "trailing data: header announces " + std::to_string(payload) +
                                          " payload bytes, file has " + std::to_string(payload + 2));

  aspace::proto::ActionModelFile file;
  ASSERT_TRUE(file.ParseFromString(good.substr(16)));
  auto rewrap = [](const aspace::proto::ActionModelFile& f) { return wrap(f); };
  auto major2 = file;
  major2.mutable_version()->set_major(2);
  EXPECT_EQ(expectError(rewrap(major2)), "schema major version 2, this reader understands major 1");
  auto minor7 = file;  // a newer minor version is accepted
  minor7.mutable_version()->set_minor(7);
  EXPECT_NO_THROW(ModelFile::decode(rewrap(minor7), "minor.aspm"));
  auto shortEigen = file;
  shortEigen.mutable_eigenvectors()->mutable_values()->RemoveLast();
  EXPECT_EQ(expectError(rewrap(shortEigen)), "eigenvectors (16 x 16): expected 256 values, found 255");
  auto hugeCount = file;  // a corrupt count must not size an allocation
  hugeCount.mutable_mean_manifold()->set_rows(4000000000u);
  EXPECT_EQ(expectError(rewrap(hugeCount)).rfind("mean_manifold (4000000000 x ", 0), 0u);
  auto badM = file;
  badM.set_m(17);
  EXPECT_EQ(expectError(rewrap(badM)), "m: expected 1..16, found 17");
  auto badCoords = file;
  badCoords.mutable_key_frames(1)->mutable_coords()->Add(0.0);
  EXPECT_EQ(expectError(rewrap(badCoords)),
            "key_frames[1].coords: expected " + std::to_string(file.m()) + " values, found " + std::to_string(file.m() + 1));
  auto badHeel = file;
  badHeel.mutable_right_heel_peak()->set_phase(1.5);
  badHeel.mutable_right_heel_peak()->set_sd(0.01);
  badHeel.mutable_right_heel_peak()->set_strides(3);
  EXPECT_EQ(expectError(rewrap(badHeel)),
            "right_heel_peak: expected phase in [0, 1) and a finite SD >= 0, found phase 1.500000, SD 0.010000");
  std::string garbage = rewrap(file);
  for (std::size_t i = 16; i < 40; ++i) garbage[i] = '\xff';
  EXPECT_EQ(expectError(garbage).rfind("checksum mismatch: stored 0x", 0), 0u);  // damaged, whatever it parses as
  EXPECT_EQ(expectError(wrap(file, false).substr(0, 16) + std::string(40, '\xff')),
            "truncated: header announces " + std::to_string(wrap(file, false).size() - 16) + " payload bytes, file has 40");
  std::string unsealed = wrap(file, false);  // no checksum: read as a file of before 1.4 would be
  for (std::size_t i = 16; i < 40; ++i) unsealed[i] = '\xff';
  EXPECT_EQ(expectError(unsealed), "payload is not a valid aspace.proto.ActionModelFile message");
  try {
    ModelFile::load("/nonexistent/dir/model.aspm");
    ADD_FAILURE();
  } catch (const ModelFileError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/dir/model.aspm: no such file");
  }
}

TEST(ModelFile, ChecksumAndContentsAreChecked) {
  const std::string good = ModelFile::encode(trained());
  // The payload ends with field 22: tag B5 01 and the CRC-32C of what precedes it.
  ASSERT_GE(good.size(), 22u);
  EXPECT_EQ(good.substr(good.size() - 6, 2), "\xB5\x01");
  std::uint32_t stored = 0;
  for (int b = 0; b < 4; ++b) stored |= std::uint32_t(static_cast<unsigned char>(good[good.size() - 4 + b])) << (8 * b);
  EXPECT_EQ(stored, aspace::base::Crc32c::of(good.data() + 16, good.size() - 22));
  EXPECT_NO_THROW(ModelFile::decode(good, "good.aspm"));
  // Any single flipped bit is refused.
  for (std::size_t bit : {std::size_t{8 * 16 + 3}, 8 * (good.size() / 2), 8 * (good.size() - 5) + 1, 8 * (good.size() - 1) + 7}) {
    std::string flipped = good;
    flipped[bit / 8] = static_cast<char>(flipped[bit / 8] ^ (1 << (bit % 8)));
    EXPECT_THROW(ModelFile::decode(flipped, "flip.aspm"), ModelFileError) << bit;
  }
  aspace::proto::ActionModelFile file;
  ASSERT_TRUE(file.ParseFromString(good.substr(16)));
  EXPECT_EQ(file.version().minor(), ModelFile::kMinorVersion);
  EXPECT_EQ(ModelFile::kMinorVersion, 7u);
  auto old = file;  // 1.0 to 1.3 files have no checksum and still load
  for (int minor : {0, 1, 2, 3}) {
    old.mutable_version()->set_minor(minor);
    EXPECT_NO_THROW(ModelFile::decode(wrap(old, false), "old.aspm")) << minor;
  }
  old.mutable_version()->set_minor(4);  // 1.4: the checksum, no variants; 1.5: no stability
  EXPECT_NO_THROW(ModelFile::decode(wrap(old), "old.aspm"));
  old.mutable_version()->set_minor(5);
  EXPECT_NO_THROW(ModelFile::decode(wrap(old), "old.aspm"));
  old.mutable_version()->set_minor(6);  // 1.6: stability, no presence rule
  EXPECT_NO_THROW(ModelFile::decode(wrap(old), "old.aspm"));
  old.mutable_version()->set_minor(4);
  EXPECT_EQ(expectError(wrap(old, false)),
            "checksum missing: a model file of version 1.4 ends with its CRC-32C (the file is damaged)");
  EXPECT_EQ(expectError(wrap(file, false)),
            "checksum missing: a model file of version 1.7 ends with its CRC-32C (the file is damaged)");
  auto nanMean = file;
  nanMean.set_mean(0, std::nan(""));
  EXPECT_EQ(expectError(wrap(nanMean)), "mean: expected finite values, found nan at value 0");
  auto negative = file;
  negative.set_eigenvalues(negative.eigenvalues_size() - 1, -1e-3);
  EXPECT_EQ(expectError(wrap(negative)).rfind("eigenvalues[15]: expected >= 0 (a variance), found -0.001", 0), 0u);
  auto skew = file;
  skew.mutable_eigenvectors()->set_values(1, skew.eigenvectors().values(1) + 0.1);
  EXPECT_EQ(expectError(wrap(skew)).rfind("eigenvectors: expected an orthonormal basis", 0), 0u);
}

TEST(ModelFile, VariantsRoundTripAfterTheChecksumFieldOfVersion14) {
  // 1.5 stores variants in field 23; field 22 stays 1.4's checksum, still the payload's last 6
  // bytes, so a 1.4 reader checks the file as before and skips the variants as an unknown field.
  ActionModel model = trained();
  ActionModel twin = trained();
  twin.variant = "lower-body-12";
  twin.mean *= 0.5;
  model.variants.push_back(twin);
  const std::string bytes = ModelFile::encode(model);
  EXPECT_EQ(bytes.substr(bytes.size() - 6, 2), "\xB5\x01");
  aspace::proto::ActionModelFile file;
  ASSERT_TRUE(file.ParseFromString(bytes.substr(16)));
  ASSERT_EQ(file.variants_size(), 1);
  EXPECT_EQ(file.variants(0).payload_crc32c(), 0u) << "the file's checksum covers its variants";
  EXPECT_EQ(file.GetDescriptor()->FindFieldByName("variants")->number(), 23);
  EXPECT_EQ(file.GetDescriptor()->FindFieldByName("payload_crc32c")->number(), 22);
  const ActionModel back = ModelFile::decode(bytes, "variants.aspm");
  ASSERT_EQ(back.variants.size(), 1u);
  EXPECT_EQ(back.variants[0].variant, "lower-body-12");
  EXPECT_TRUE(bitEqual(back.variants[0].mean, twin.mean));
  EXPECT_EQ(back.withVariant("lower-body-12"), &back.variants[0]);
  // One level only, each variant once; the error names the variant.
  auto refusal = [](const std::string& bytes) {
    try {
      ModelFile::decode(bytes, "bad.aspm");
    } catch (const ModelFileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto nested = file;
  *nested.mutable_variants(0)->add_variants() = file.variants(0);
  EXPECT_EQ(refusal(wrap(nested)), "bad.aspm: variants[0]: a variant carries variants of its own (one level only)");
  auto twice = file;
  *twice.add_variants() = file.variants(0);
  EXPECT_EQ(refusal(wrap(twice)), "bad.aspm: variants[1]: variant 'lower-body-12' given twice");
}
}  // namespace ASPACE_TEST_FILE
