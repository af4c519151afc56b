"""/v1/rigs: users' own skeletons and the built-in ones, and the ``rig=`` every output takes."""
