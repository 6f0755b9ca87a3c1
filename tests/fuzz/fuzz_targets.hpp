// libFuzzer entry points for every parser a user's file reaches.  Each must accept any bytes:
// a tetherplan::Error is the expected answer to bad input; any other exception, a crash, a leak
// or undefined behaviour is a bug.
#pragma once

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
