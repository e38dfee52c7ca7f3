// SharedServerTest: a GoogleTest fixture whose suite shares one in-process server
// (TestServerOptions: memory store, one slot) on a random-weights model file, both made once
// per suite. Derive a suite from it and reach the server through server_.
#ifndef TRANSMOMO_TESTS_SERVICE_SHARED_SERVER_TEST_H_
#define TRANSMOMO_TESTS_SERVICE_SHARED_SERVER_TEST_H_

#include <gtest/gtest.h>

#include <string>

#include "tests/service/test_model.h"
#include "tests/service/test_server.h"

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

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVICE_SHARED_SERVER_TEST_H_
