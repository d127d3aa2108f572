# What the mission decided, as it happened: published on /mission_events by the optimizer (and its
# mission watch) and flight_guard, written to the results folder's events.csv (docs/missions.md).
# The kinds (a string constant's value runs to the end of its line, so they are explained here):
#   waited:   the optimizer waits for a server, the estimate or the preflight answer (subject: what)
#   placed:   a restarted EKF was put back at its last estimate (subject: the EKF's node)
#   restored: a restarted map node was given the mission's seen set back (subject: the node)
#   goal:     a goal did not succeed, the cycle marks from where the drone is (subject: its outcome)
#   guarded:  flight_guard changed its mode (subject: the mode: nominal, navdata_silent, ...)
#   stopped:  the mission ended other than done (subject: stopped or failed; reason: why)
#   done:     the mission reached its target or its cycle cap
string WAITED=waited
string PLACED=placed
string RESTORED=restored
string GOAL=goal
string GUARDED=guarded
string STOPPED=stopped
string DONE=done
Header header    # stamp: the ROS time of the decision
string source    # the node that decided
string kind      # one of the above
string subject   # what it concerns: a node, a mode, an outcome
string reason    # why, in words
