"""The growth wing: growth morphs between overlapping shapes.

planar decides how two planar shapes grow (regions, or outlines as vertex paths); meshes grows
closed triangle meshes; similar morphs similar meshes vertex by vertex; outline finds planar
outlines in mesh data. options holds the methods' names and defaults, inputs the checks.
"""
