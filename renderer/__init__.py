"""Rendering lab: scene, meshes, shadow volumes and their passes, on one ModernGL context."""
