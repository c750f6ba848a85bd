"""Shared test setup. Reference material of ../shared: see reference_material.py."""
