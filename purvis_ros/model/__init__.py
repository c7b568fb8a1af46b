"""Physics core of the Purvis (1981) inflation model; no ROS imports."""
