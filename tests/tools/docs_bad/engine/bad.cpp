// Cites a section docs/method.md does not have: tools/check_docs.py must refuse it.
// method.md §2.1
