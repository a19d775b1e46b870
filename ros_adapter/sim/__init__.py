"""The simulated Pepper and world."""
