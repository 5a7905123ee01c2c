#include "vertebra/splines/contact_phases.h"

#include <cmath>
#include <sstream>

namespace vertebra {

double ContactPhases::StartTime(int phase) const {
  double t = 0.0;
  for (int i = 0; i < phase && i < num_phases(); ++i) t += durations[i];
  return CanonicalTime(t);
}

double ContactPhases::TotalDuration() const { return StartTime(num_phases()); }

int ContactPhases::PhaseAt(double t, Side side) const {
  double end = 0.0;
  for (int i = 0; i + 1 < num_phases(); ++i) {
    end += durations[i];
    const double boundary = CanonicalTime(end);
    if (side == Side::kAfter ? t < boundary : t <= boundary) return i;
  }
  return num_phases() - 1;
}

Status ContactPhases::Validate(const std::string& context) const {
  if (durations.empty()) return InvalidArgument(context + ".durations: empty, expected at least one phase");
  for (int i = 0; i < num_phases(); ++i) {
    const double d = durations[i];
    if (!std::isfinite(d) || !(d > 0.0)) {
      std::ostringstream s;
      s << context << ".durations[" << i << "] = " << d << ", expected a finite duration > 0 [s]";
      return InvalidArgument(s.str());
    }
  }
  return Status::Ok();
}

}  // namespace vertebra
