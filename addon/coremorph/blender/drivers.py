"""Drivers that read one property of another datablock, the way every coremorph result is live."""


def drive(owner, path: str, source, source_path: str, expression=None, index: int = -1, name: str = "v"):
    """Drives owner.path (component `index` of a vector) from source.source_path.

    With no expression the driver passes the value through (SUM of one variable), so that the
    driver F-curve's own keyframes, if any, map it. An expression names the value `name`;
    keep it to Blender's simple expressions (arithmetic, comparisons, and/or, min/max), which
    run without Python and so with auto-run scripts off.
    """
    fc = owner.driver_add(path) if index < 0 else owner.driver_add(path, index)
    while fc.modifiers:  # a new driver F-curve maps x → x by a Generator modifier
        fc.modifiers.remove(fc.modifiers[0])
    drv = fc.driver
    var = drv.variables.new()
    var.name = name
    var.type = "SINGLE_PROP"
    var.targets[0].id_type = source.bl_rna.identifier.upper()  # "Object" → "OBJECT", "Key" → "KEY"
    var.targets[0].id = source
    var.targets[0].data_path = source_path
    if expression:
        drv.type = "SCRIPTED"
        drv.expression = expression
    else:
        drv.type = "SUM"
    return fc
