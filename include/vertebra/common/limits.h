// Every input limit of Vertebra, defined once. ProblemConfig::Validate(), the
// file readers, the CLI tools and vertebra-ik's options check against these
// constants, so a problem file, a command-line flag and a service request
// with the same value get the same answer. Units are in each name's comment.
// The user-facing list is in README.md ("Input limits").
#pragma once

#include <cstddef>

namespace vertebra::limits {

// ----------------------------------------------------------------- files [bytes]
// Only regular files are read (no devices, FIFOs or directories); a larger
// file is refused before it is read.
inline constexpr std::size_t kMaxUrdfBytes = std::size_t{8} << 20;          // robot URDF
inline constexpr std::size_t kMaxRoleFileBytes = std::size_t{1} << 20;      // config/robots/*.yaml
inline constexpr std::size_t kMaxProblemFileBytes = std::size_t{4} << 20;   // config/problems/*.yaml
inline constexpr std::size_t kMaxGaitsFileBytes = std::size_t{1} << 20;     // gaits_file
inline constexpr std::size_t kMaxHeightMapBytes = std::size_t{32} << 20;    // terrain.file (height map)
inline constexpr std::size_t kMaxPlanJsonBytes = std::size_t{16} << 20;     // plan.json (as the service)
inline constexpr std::size_t kMaxTrajectoryCsvBytes = std::size_t{256} << 20;  // trajectory.csv
inline constexpr std::size_t kMaxStateJsonBytes = std::size_t{1} << 20;     // vertebra-model --state

// ------------------------------------------------------------------ names
inline constexpr std::size_t kMaxNameLength = 256;   // robot id, gait, terrain name, keys [characters]

// ------------------------------------------------------- problem: time [s]
inline constexpr double kMaxDuration = 60.0;         // horizon T
inline constexpr double kMinDiscretizationDt = 1e-3; // base_node_dt, dynamics_dt, rom_dt, contact_dt
inline constexpr double kMaxPointsPerFamily = 10000; // T / dt for each of the four spacings [count]
inline constexpr double kMaxSolverTime = 3600.0;     // solver.max_time (also the service deadline)

// -------------------------------------------- problem: space [m], [rad], [m/s]
inline constexpr double kMaxCoordinate = 1000.0;     // |x|, |y|, |z| of start, goal, reference points
inline constexpr double kMaxDistance = 100.0;        // |distance| along the heading
inline constexpr double kMaxAngle = 100.0;           // |yaw|, |euler| of start, goal, reference [rad]
inline constexpr double kMaxBaseSpeed = 20.0;        // |initial velocity| per component [m/s]
inline constexpr double kMaxBoundLength = 10.0;      // |foot_separation_min|, |swing_clearance| [m]
inline constexpr double kMaxHeightFraction = 10.0;   // bounds.base_height_max (fraction of nominal)
inline constexpr double kMaxTiltBound = 1.5;         // roll_max, pitch_max, max_stance_slope [rad] (exclusive)
inline constexpr double kMaxFriction = 10.0;         // friction_coefficient [-]
inline constexpr double kMaxWeight = 1e6;            // every cost / reference weight [-]
inline constexpr double kMaxTolerance = 1e3;         // solver.tolerance [natural units]
inline constexpr int kMaxPieces = 10;                // swing_pieces, stance_force_pieces [count]
inline constexpr int kMaxOuterIterations = 1000;
inline constexpr int kMaxInnerIterations = 100000;
inline constexpr int kMaxThreads = 256;
inline constexpr std::size_t kMaxReferencePoints = 10000;
inline constexpr std::size_t kMaxHeightMapSamples = std::size_t{1} << 20;  // rows * cols (as the service)

// --------------------------------------------------- trajectories and IK
inline constexpr double kMaxOutputRate = 10000.0;    // output.rate / vertebra-solve --rate [Hz]
inline constexpr double kMaxIkRate = 1e5;            // vertebra-ik --rate (as the service) [Hz]
inline constexpr double kMinCollocationDt = 1e-3;    // vertebra-ik --collocation-dt [s]
inline constexpr double kMaxSamples = 200000;        // samples of one joint trajectory (rate * T + 1)
inline constexpr double kMaxTrajectoryRows = 1e6;    // rows of a trajectory.csv read back
// |value| of every number read from plan.json nodes/blocks and trajectory.csv
// cells (positions [m], velocities, accelerations, forces [N], angles [rad]).
inline constexpr double kMaxPlanValue = 1e9;  // far beyond any real plan, far from overflow
inline constexpr double kMaxIkThreshold = 1e6;       // --sigma-min [m/rad], --condition-max [-]

// ------------------------------------------------------------------ robots
inline constexpr double kMaxLinkMass = 1e4;          // one URDF link [kg]
inline constexpr double kMaxLinkInertia = 1e4;       // one URDF inertia entry [kg m^2]
inline constexpr double kMaxRobotLength = 100.0;     // |URDF origin xyz|, role-file offsets and centres [m]
inline constexpr int kMaxUrdfElements = 10000;       // links + joints of one URDF [count]

}  // namespace vertebra::limits
