"""Renderers: they read a Derivation and never compute kinematics themselves."""
