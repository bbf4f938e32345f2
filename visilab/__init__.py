"""visilab: stencil shadow volumes and FAB-MAP localisation, studied side by side.

The installed package is one namespace laid out over the checkout's top-level folders
(setuptools' package-dir mapping in ``pyproject.toml``):

- ``visilab.app`` (``app/``): the command line and the Dear PyGui study app;
- ``visilab.renderer`` (``renderer/``): the GL context, scene, meshes and shadow techniques;
- ``visilab.localization`` (``localization/``): GIST, words, Chow-Liu, FAB-MAP and FAB-MAP*;
- ``visilab.assets`` (``assets/``): shaders and meshes.
- ``visilab.files`` (here): the one atomic file writer (and image reader) all of them use.

Arrows point one way: ``app`` uses the other two, ``localization`` uses ``renderer`` only
to render its synthetic library, and nothing imports ``app``.
"""
