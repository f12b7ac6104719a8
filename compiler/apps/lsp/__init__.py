"""`skillc lsp`: a language server for `.skill` files (pygls, stdio).

:mod:`.command` is the click command (it imports pygls only when it runs, so
``skillc --help`` stays fast); :mod:`.index` analyses a document with the
compiler's own loader, checker and scope and records where every name is
defined and used; :mod:`.completion` and :mod:`.features` turn that into LSP
answers; :mod:`.positions` converts columns to the client's encoding;
:mod:`.server` wires them to pygls.  See ``docs/editors.md``.
"""
