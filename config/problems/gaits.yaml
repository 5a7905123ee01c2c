# Gait phase durations [s] for vertebra::GaitLibrary (include/vertebra/problem/gait.h).
# The same values are embedded in the code as defaults; any value left out here keeps
# its default. The contact pattern of each gait is fixed in code (see gait.h); the
# schedule scales all cycle durations uniformly so whole cycles fill the horizon
# between the initial and final all-feet stance.
schema_version: 1
initial_stance: 0.3        # all four feet down at the start
final_stance: 0.3          # all four feet down at the end
gaits:
  stand: {}                # every foot in stance for the whole horizon
  walk:                    # lateral sequence LH, LF, RH, RF; one foot in the air at a time
    swing: 0.3
    four_stance: 0.1       # all four down between two swings
  trot:                    # diagonal pairs LF+RH, RF+LH
    swing: 0.3
    four_stance: 0.05
  pace:                    # lateral pairs LF+LH, RF+RH
    swing: 0.3
    four_stance: 0.05
  bound:                   # front pair, then hind pair
    swing: 0.3
    four_stance: 0.05
  gallop:                  # transverse: LH, LH+RH, RH+LF, LF+RF, RF, flight
    single_stance: 0.05
    double_stance: 0.1
    flight: 0.1
  pronk:                   # all four together
    stance: 0.2
    flight: 0.15
