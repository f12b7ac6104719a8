"""BehaviorTree.CPP foundation shared by the compiler and the runtime.

``xml_io`` is the one safe XML reader; ``nodes`` is the one table of builtin
nodes.  This package imports nothing else from skillc except
``skillc.compiler.diagnostics``, so the runtime may use it.
"""
