// Writing a processor plugin: a shared library named by <Plugin path="..."/>
// in aura.cfg that registers processors when Aura loads it.
//
//   #include "aura/sdk/Plugin.h"
//   AURA_PLUGIN(registry) { registry.add<MyProcessor>("my_processor"); }
//
// The macro defines the one extern "C" entry point, aura_plugin_init. It
// refuses to register anything when the host's processor API version
// differs from the one the plugin was built against, and it turns any
// exception into an error code and message: exceptions never cross the
// library boundary.
#pragma once

#include <cstddef>
#include <cstdio>
#include <exception>

#include "aura/sdk/Processor.h"

// Normally the version of the headers the plugin is compiled with.
#ifndef AURA_PLUGIN_BUILT_FOR_API
#define AURA_PLUGIN_BUILT_FOR_API ::aura::kProcessorApiVersion
#endif

extern "C" {
// Returns 0 on success; otherwise writes a message into error.
using AuraPluginInit = int (*)(int hostApiVersion, aura::ProcessorRegistry* registry, char* error,
                               std::size_t errorSize);
}

#define AURA_PLUGIN(registryName)                                                                  \
  static void auraPluginRegister(::aura::ProcessorRegistry& registryName);                         \
  extern "C" __attribute__((visibility("default"))) int aura_plugin_init(                          \
      int hostApiVersion, ::aura::ProcessorRegistry* registry, char* error, std::size_t errorSize) { \
    if (hostApiVersion != AURA_PLUGIN_BUILT_FOR_API) {                                             \
      std::snprintf(error, errorSize, "built for processor API version %d, this Aura has %d",      \
                    int(AURA_PLUGIN_BUILT_FOR_API), hostApiVersion);                               \
      return 1;                                                                                    \
    }                                                                                              \
    try {                                                                                          \
      auraPluginRegister(*registry);                                                               \
      return 0;                                                                                    \
    } catch (const std::exception& e) {                                                            \
      std::snprintf(error, errorSize, "%s", e.what());                                             \
    } catch (...) {                                                                                \
      std::snprintf(error, errorSize, "unknown exception while registering");                     \
    }                                                                                              \
    return 2;                                                                                      \
  }                                                                                                \
  static void auraPluginRegister(::aura::ProcessorRegistry& registryName)
