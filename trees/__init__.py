"""Behaviour-tree factories: one subtree per attention mode, and the root."""
