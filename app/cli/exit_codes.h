#pragma once
// What every `gpm` command returns.
namespace gpm {

inline constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitCancelled = 130;

}  // namespace gpm
