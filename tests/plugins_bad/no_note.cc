// A shared library that is not a kron plugin: no ABI note.
extern "C" int not_a_plugin() { return 1; }
