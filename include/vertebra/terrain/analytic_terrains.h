// Example terrains in closed form, similar in spirit to TOWR's test terrains. Features
// run across the x axis (the robot walks along +x from x = 0) unless stated otherwise.
// Every edge is smoothed with SmoothStep / SmoothRamp over `smoothing` [m] (default
// 0.02 m, centred on the nominal edge; smooth_step.h), so h is C2 everywhere and the
// optimizer always sees a gradient. Lengths in [m], angles in [rad].
// Constructors expect valid parameters (@pre); MakeTerrain (terrain_factory.h) validates
// user input and names the offending field.
#pragma once

#include "vertebra/terrain/terrain.h"

namespace vertebra {

// h = height everywhere.
class FlatTerrain final : public Terrain {
 public:
  struct Params {
    double height = 0.0;
  };
  explicit FlatTerrain(const Params& p) : p_(p) {}
  HeightDerivatives CalcHeightDerivatives(double x, double y) const override;
  std::string name() const override { return "flat"; }

 private:
  Params p_;
};

// A raised block: h = height for x in [start, start + length], 0 elsewhere.
class BlockTerrain final : public Terrain {
 public:
  struct Params {
    double start = 1.0;      // x of the rising edge
    double length = 1.5;     // extent along x (> smoothing)
    double height = 0.25;    // may be negative (a trench of finite length)
    double smoothing = 0.02; // edge width (> 0)
  };
  explicit BlockTerrain(const Params& p) : p_(p) {}
  HeightDerivatives CalcHeightDerivatives(double x, double y) const override;
  std::string name() const override { return "block"; }

 private:
  Params p_;
};

// Stairs up: num_steps steps of rise `step_height` and run `step_length`, the first edge
// at x = start; after the last step the top stays flat at num_steps * step_height.
class StairsTerrain final : public Terrain {
 public:
  struct Params {
    double start = 1.0;
    double step_length = 0.3;   // run (> smoothing)
    double step_height = 0.15;  // rise
    double num_steps = 3;       // integer >= 1
    double smoothing = 0.02;
  };
  explicit StairsTerrain(const Params& p) : p_(p) {}
  HeightDerivatives CalcHeightDerivatives(double x, double y) const override;
  std::string name() const override { return "stairs"; }

 private:
  Params p_;
};

// A pit across the path: h = -depth for x in [start, start + width], 0 elsewhere.
class GapTerrain final : public Terrain {
 public:
  struct Params {
    double start = 1.0;
    double width = 0.3;      // (> smoothing)
    double depth = 0.5;      // > 0
    double smoothing = 0.02;
  };
  explicit GapTerrain(const Params& p) : p_(p) {}
  HeightDerivatives CalcHeightDerivatives(double x, double y) const override;
  std::string name() const override { return "gap"; }

 private:
  Params p_;
};

// A ramp: flat (h = 0) up to x = start, rising at `angle` for `length` along x, then a
// flat top at length * tan(angle). The two kinks are rounded over `smoothing`.
class SlopeTerrain final : public Terrain {
 public:
  struct Params {
    double start = 1.0;
    double length = 1.0;     // (> smoothing)
    double angle = 0.3;      // inclination, |angle| < pi/2 (negative: downhill)
    double smoothing = 0.02;
  };
  explicit SlopeTerrain(const Params& p) : p_(p) {}
  HeightDerivatives CalcHeightDerivatives(double x, double y) const override;
  std::string name() const override { return "slope"; }

 private:
  Params p_;
};

// A chimney: for x in [start, start + length] a floor strip |y| <= half_width with walls
// on both sides inclined at `angle`:  h = tan(angle) * (|y| - half_width) for |y| > half_width.
// Outside that x range the ground is flat (h = 0). The wall foot (in y) and the chimney
// entry and exit (in x) are smoothed over `smoothing`.
class ChimneyTerrain final : public Terrain {
 public:
  struct Params {
    double start = 1.0;
    double length = 1.5;      // (> smoothing)
    double half_width = 0.1;  // half width of the floor strip (> smoothing / 2)
    double angle = 0.7;       // wall inclination, 0 < angle < pi/2
    double smoothing = 0.02;
  };
  explicit ChimneyTerrain(const Params& p) : p_(p) {}
  HeightDerivatives CalcHeightDerivatives(double x, double y) const override;
  std::string name() const override { return "chimney"; }

 private:
  Params p_;
};

}  // namespace vertebra
