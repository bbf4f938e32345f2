"""A synthetic indoor library, rendered offscreen on visilab's shared ModernGL context.

The localisation lab's built-in data: two traversals (a map run and a query run,
offset sideways and in heading, under other lighting, with a few objects moved) of a
robot route through aisles of procedurally textured bookshelves, with exact poses.

Public API::

    config = SynthConfig(seed=0, frames=500, size=(320, 240))
    write_dataset("lib", config, progress=None)          # lib/map, lib/query, lib/metadata.json
    names, poses = read_poses("lib/map")
    config = config_from_metadata(read_metadata("lib"))
    image = render_poses(config, "map", poses[:1])[0]    # (H, W, 3) uint8, top row first
    path = ensure_default_dataset(progress=None)          # the cached built-in dataset
"""
from .cache import (
    CACHE_ENV,
    DEFAULT_CONFIG,
    cache_root,
    default_dataset_path,
    ensure_cached,
    ensure_default_dataset,
    is_complete,
)
from .config import GENERATOR_VERSION, QueryParams, SynthConfig, with_overrides
from .layout import Layout, LibraryParams, build_layout
from .lighting import DAY, EVENING, Lighting
from .route import CameraParams, route_polyline, traversal_poses
from .scene import Scene, build_scene, build_scenes
from .traversal import (
    config_from_metadata,
    read_metadata,
    read_poses,
    render_poses,
    write_dataset,
    write_dataset_into,
)

__all__ = [
    "CACHE_ENV", "DEFAULT_CONFIG", "DAY", "EVENING", "GENERATOR_VERSION", "CameraParams", "Layout",
    "LibraryParams", "Lighting", "QueryParams", "Scene", "SynthConfig", "build_layout", "build_scene",
    "build_scenes", "cache_root", "config_from_metadata", "default_dataset_path", "ensure_cached",
    "ensure_default_dataset", "is_complete", "read_metadata", "read_poses", "render_poses",
    "route_polyline", "traversal_poses", "with_overrides", "write_dataset", "write_dataset_into",
]
