"""Re-export the public names of a compiled submodule into a package module."""


def reexport(namespace, submodule):
    names = [name for name in dir(submodule) if not name.startswith("_")]
    for name in names:
        namespace[name] = getattr(submodule, name)
    return names
