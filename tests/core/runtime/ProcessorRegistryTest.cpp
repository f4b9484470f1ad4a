#include <gtest/gtest.h>

#include "aura/Config.h"
#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Scene.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/Processor.h"
#include "core/runtime/BuiltinModules.h"

namespace aura {
namespace {

class CountingProcessor : public Processor {
 public:
  unsigned every = 0;
  std::string mode;
  int calls = 0;

 private:
  void doConfigure(ProcessorParams& params, Environment&) override {
    every = params.Unsigned("every", 1, 1, 100);
    mode = params.String("mode", "fast", {"fast", "slow"});
  }
  void doProcess(Frame&) override { ++calls; }
};

ProcessorConfig config(std::map<std::string, std::string> params) {
  return ProcessorConfig{"counting", std::move(params), "test.cfg", 7};
}

// A real headless environment (OSMesa), shared by the tests of this file.
Environment& environment() {
  static Environment env(Config{}, "default");
  return env;
}

TEST(ProcessorRegistry, builtinsAreRegistered) {
  ProcessorRegistry r;
  for (const BuiltinModule& module : BuiltinModules()) module.init(r);
  EXPECT_TRUE(r.contains("opengl"));
  EXPECT_TRUE(r.contains("present"));
}

TEST(ProcessorRegistry, unknownNameListsTheKnownOnes) {
  ProcessorRegistry r;
  r.add<CountingProcessor>("counting");
  r.add<CountingProcessor>("another");
  try {
    r.create(ProcessorConfig{"cul", {}, "aura.cfg", 12});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "aura.cfg:12: Processor.name: bad value \"cul\" (expected a known processor: another, counting)");
  }
}

TEST(ProcessorRegistry, duplicateNameIsAUsageError) {
  ProcessorRegistry r;
  r.add<CountingProcessor>("counting");
  EXPECT_THROW(r.add<CountingProcessor>("counting"), UsageError);
}

TEST(Processor, paramsAreReadWithDefaults) {
  CountingProcessor p;
  p.Configure(config({{"every", "5"}}), environment());
  EXPECT_EQ(p.every, 5u);
  EXPECT_EQ(p.mode, "fast");
  EXPECT_EQ(p.Name(), "counting");
}

TEST(Processor, badParamValuesAreConfigErrors) {
  struct Case {
    std::map<std::string, std::string> params;
    const char* message;
  };
  const Case cases[] = {
      {{{"every", "0"}}, "test.cfg:7: counting.every: bad value \"0\" (expected an integer in [1, 100])"},
      {{{"every", "x"}}, "test.cfg:7: counting.every: bad value \"x\" (expected an integer in [1, 100])"},
      {{{"mode", "medium"}}, "test.cfg:7: counting.mode: bad value \"medium\" (expected one of: fast, slow)"},
      {{{"evry", "2"}}, "test.cfg:7: counting.evry: unknown parameter (expected one of: every, mode)"},
  };
  for (const Case& c : cases) {
    CountingProcessor p;
    try {
      p.Configure(config(c.params), environment());
      ADD_FAILURE() << "expected ConfigError for " << c.message;
    } catch (const ConfigError& e) {
      EXPECT_STREQ(e.what(), c.message);
    }
  }
}

TEST(Processor, processBeforeConfigureIsAUsageError) {
  CountingProcessor p;
  Scene scene;
  Frame frame(scene, environment(), environment().Target());
  try {
    p.Process(frame);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "aura::Processor::Process(): called before Configure()");
  }
  EXPECT_EQ(p.calls, 0);
  p.Configure(config({}), environment());
  p.Process(frame);
  EXPECT_EQ(p.calls, 1);
}

TEST(Processor, configuringTwiceIsAUsageError) {
  CountingProcessor p;
  p.Configure(config({}), environment());
  EXPECT_THROW(p.Configure(config({}), environment()), UsageError);
}

}  // namespace
}  // namespace aura
