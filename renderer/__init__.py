"""Rendering lab: scene, meshes, shadow volumes and their passes, on one ModernGL context.

Geometry (`scene`, `mesh`, `connectivity`, `shadow_volume`, `raycast`) is plain numpy; the
passes are data (`passes`); only `gl_stencil` calls PyOpenGL; `context` makes the one
ModernGL context; `options` names the techniques, volume builders and overlays;
`shadow_renderer` runs a frame on it, each technique (`techniques`) preparing its
frame and drawing its passes from pooled buffers (`buffers`; the scene's shapes stay
there, `scene_buffer`) with its programs (`shaders`); `bench` measures them.
"""
