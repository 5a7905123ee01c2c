# Identifies a goal: its id and the time it was accepted.
unique_identifier_msgs/UUID goal_id
builtin_interfaces/Time stamp
