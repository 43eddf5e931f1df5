#pragma once

#include "lineloc/render/context.h"
#include "lineloc/render/renderer.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace lineloc::render::testing {

// A test with an OSMesa context of 160x120 made current; skipped, with the reason, when
// libOSMesa cannot be loaded (a fresh machine without libosmesa6).
class OsmesaTest : public ::testing::Test {
 protected:
  static constexpr int kWidth = 160;
  static constexpr int kHeight = 120;

  void SetUp() override {
    ContextOptions options;
    options.backend = "osmesa";
    options.width = kWidth;
    options.height = kHeight;
    std::string error;
    context_ = CreateContext(options, &error);
    if (!context_ && error.find("cannot load libOSMesa") != std::string::npos) {
      GTEST_SKIP() << error;
    }
    ASSERT_NE(context_, nullptr) << error;
  }

  std::unique_ptr<Renderer> MakeRenderer(int width = kWidth, int height = kHeight) {
    std::string error;
    auto renderer = Renderer::Create(width, height, &error);
    EXPECT_NE(renderer, nullptr) << error;
    return renderer;
  }

  std::unique_ptr<Context> context_;
};

}  // namespace lineloc::render::testing
