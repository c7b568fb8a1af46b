"""Real-time parachute inflation estimates for ROS 2 (Purvis 1981 model)."""
