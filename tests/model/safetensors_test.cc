// The weights file: round trip, corrupt and mismatched files rejected with clear errors.
#include "model/safetensors.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "model/model_file.h"

namespace transmomo {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("transmomo_test_" + name)).string();
}

TEST(SafetensorsTest, EncodeDecodeRoundTrip) {
  TensorFile f;
  f.tensors["a"] = torch::randn({3, 4});
  f.tensors["b"] = torch::arange(5, torch::kInt64);
  f.metadata["hello"] = "world";
  auto bytes = EncodeSafetensors(f);
  ASSERT_TRUE(bytes.ok());
  auto g = DecodeSafetensors(*bytes);
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_TRUE(torch::equal(g->tensors.at("a"), f.tensors.at("a")));
  EXPECT_TRUE(torch::equal(g->tensors.at("b"), f.tensors.at("b")));
  EXPECT_EQ(g->metadata.at("hello"), "world");
}

TEST(SafetensorsTest, CorruptBytesAreRejected) {
  TensorFile f;
  f.tensors["a"] = torch::randn({100});
  std::string bytes = *EncodeSafetensors(f);
  auto truncated = DecodeSafetensors(bytes.substr(0, bytes.size() - 10));
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.status().message().find("outside"), std::string::npos) << truncated.status();
  std::string bad_header = bytes;
  bad_header[8] = '#';  // the JSON's opening brace
  EXPECT_FALSE(DecodeSafetensors(bad_header).ok());
  EXPECT_FALSE(DecodeSafetensors("abc").ok());
  std::string huge = bytes;
  huge[7] = 0x7f;  // header length far beyond the file
  EXPECT_FALSE(DecodeSafetensors(huge).ok());
}

TEST(ModelFileTest, SaveLoadRoundTripKeepsWeightsStatsAndMetadata) {
  ModelBundle m = NewModel(5);
  m.stats.mean = torch::randn({15, 2});
  m.stats.std = torch::rand({15, 2}) + 0.5;
  m.metadata["model_version"] = "test-1";
  const std::string path = TempPath("model.safetensors");
  ASSERT_TRUE(SaveModel(path, m).ok());
  auto loaded = LoadModel(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->version(), "test-1");
  EXPECT_TRUE(torch::equal(loaded->stats.mean, m.stats.mean));
  auto a = m.autoencoder->named_parameters(), b = loaded->autoencoder->named_parameters();
  for (const auto& item : a) EXPECT_TRUE(torch::equal(item.value(), b[item.key()])) << item.key();
  EXPECT_TRUE(loaded->has_discriminator);
  std::filesystem::remove(path);
}

TEST(ModelFileTest, MismatchedFileSaysWhatDiffers) {
  ModelBundle m = NewModel(5);
  TensorFile f;
  AddModelToFile(m, &f);
  f.tensors["autoencoder.decoder.conv0.weight"] = torch::zeros({10, 10, 7});
  f.tensors.erase("autoencoder.view_encoder.conv2.bias");
  f.tensors["autoencoder.extra.weight"] = torch::zeros({1});
  auto loaded = ModelFromFile(f);
  ASSERT_FALSE(loaded.ok());
  const std::string msg(loaded.status().message());
  EXPECT_NE(
      msg.find("'autoencoder.decoder.conv0.weight' has shape [10, 10, 7], expected [256, 392, 7]"),
      std::string::npos)
      << msg;
  EXPECT_NE(msg.find("missing tensor 'autoencoder.view_encoder.conv2.bias'"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("unexpected tensor 'autoencoder.extra.weight'"), std::string::npos) << msg;
}

TEST(ModelFileTest, FileOfAnotherFormatIsRejected) {
  TensorFile f;
  f.tensors["x"] = torch::zeros({1});
  auto loaded = ModelFromFile(f);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.status().message().find("not a transmomo model"), std::string::npos);
}

TEST(ModelFileTest, MissingFileIsNotFound) {
  auto loaded = LoadModel("/nonexistent/model.safetensors");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace transmomo
