// Keller's schedule for the quasi-random walk (conventions.md §2): level j holds N_j = floor(rho^j N)
// paths, `Start` multiplied by rho from level to level and never rounded in between.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace irad {

// rho-bar is clamped below this so that the walk terminates.
inline constexpr double kMaxMeanAlbedo = 1.0 - 1e-4;

enum class ScheduleLimit { None, MaxBounces, VplBudget };

struct WalkSchedule {
    std::vector<uint64_t> pathsAtLevel;  // N_0 = N, N_1, ... (all > 0)
    double meanAlbedo = 0;               // rho-bar as used (clamped)
    ScheduleLimit limit = ScheduleLimit::None;
    int levelsWanted = 0;                // levels the unlimited series would have had
    double energyLeftOut = 0;            // estimated fraction of VPL energy not made
    uint64_t totalPaths() const;         // sum of N_j
};

// maxBounces < 0: no limit; maxVpls: a bound on sum N_j (0: no bound).
WalkSchedule kellerSchedule(uint64_t paths, double meanAlbedo, int maxBounces, uint64_t maxVpls);

// The budget that does not bind for rho-bar <= 0.9: sum_j floor(0.9^j N) <= 10 N.
uint64_t defaultVplBudget(uint64_t paths);

}  // namespace irad
