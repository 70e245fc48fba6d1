"""Independent references for the symbolic model: numpy, Pinocchio, MuJoCo."""
