"""The benchmarks that need ROS: a whole mission, its faults, the localization in flight."""
