// GoogleTest fixtures with in-process servers (TestServerOptions: memory store, one slot) on a
// random-weights model file made once per suite:
//   SharedServerTest  one server for the whole suite (server_)
//   FreshServerTest   a new server, and a stub on it, for every test (server_, stub_)
#ifndef TRANSMOMO_TESTS_SERVER_SHARED_SERVER_TEST_H_
#define TRANSMOMO_TESTS_SERVER_SHARED_SERVER_TEST_H_

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "tests/server/test_model.h"
#include "tests/server/test_server.h"

namespace transmomo::testing {

class SharedServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new std::string(MakeTestModelFile());
    server_ = new TestServer(TestServerOptions(*model_));
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
    delete model_;
    model_ = nullptr;
  }

  static inline std::string* model_ = nullptr;  // the model file's path
  static inline TestServer* server_ = nullptr;
};

class FreshServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new std::string(MakeTestModelFile()); }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }
  void SetUp() override {
    server_ = std::make_unique<TestServer>(TestServerOptions(*model_));
    stub_ = server_->stub();
  }

  static inline std::string* model_ = nullptr;  // the model file's path
  std::unique_ptr<TestServer> server_;
  std::unique_ptr<v1::Retargeter::Stub> stub_;
};

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVER_SHARED_SERVER_TEST_H_
