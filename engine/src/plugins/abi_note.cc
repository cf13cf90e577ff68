// Reads the ".note.kron" ABI stamp from an ELF file's section table, so a plugin
// built for another ABI major is refused before dlopen runs any of its code.
#include <elf.h>

#include <cstring>
#include <fstream>
#include <vector>

#include "kron/abi/kron_plugin.h"
#include "kron/engine/plugin_registry.h"

namespace kron {

bool ReadAbiNote(const std::string& path, uint32_t* major, uint32_t* minor, std::string* reason) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return *reason = "cannot open file", false;
  std::vector<char> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fits = [&](size_t off, size_t len) {
    return off <= file.size() && len <= file.size() - off;
  };

  Elf64_Ehdr eh;
  if (!fits(0, sizeof eh)) return *reason = "not an ELF file", false;
  std::memcpy(&eh, file.data(), sizeof eh);
  if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0) return *reason = "not an ELF file", false;
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB)
    return *reason = "not a 64-bit little-endian ELF file", false;
  if (eh.e_type != ET_DYN) return *reason = "not a shared library", false;
  if (eh.e_shentsize != sizeof(Elf64_Shdr) ||
      !fits(eh.e_shoff, size_t(eh.e_shnum) * sizeof(Elf64_Shdr)) || eh.e_shstrndx >= eh.e_shnum)
    return *reason = "corrupt ELF section table", false;

  std::vector<Elf64_Shdr> sh(eh.e_shnum);
  std::memcpy(sh.data(), file.data() + eh.e_shoff, sh.size() * sizeof(Elf64_Shdr));
  const Elf64_Shdr& names = sh[eh.e_shstrndx];
  for (const Elf64_Shdr& s : sh) {
    if (s.sh_name >= names.sh_size || !fits(names.sh_offset + s.sh_name, 1)) continue;
    const char* name = file.data() + names.sh_offset + s.sh_name;
    const size_t room = names.sh_size - s.sh_name;
    if (strnlen(name, room) == room || std::strcmp(name, KRON_NOTE_SECTION) != 0) continue;
    kron_abi_note note;
    if (s.sh_size < sizeof note || !fits(s.sh_offset, sizeof note))
      return *reason = "truncated " KRON_NOTE_SECTION " note", false;
    std::memcpy(&note, file.data() + s.sh_offset, sizeof note);
    if (note.namesz != 5 || note.type != KRON_NOTE_TYPE_ABI || std::strcmp(note.name, "kron") != 0)
      return *reason = "malformed " KRON_NOTE_SECTION " note", false;
    *major = note.abi_major;
    *minor = note.abi_minor;
    return true;
  }
  return *reason = "not a kron plugin: no " KRON_NOTE_SECTION
                   " ABI note (build it with "
                   "kron_add_plugin and KRON_SDK_PLUGIN or KRON_PLUGIN_ABI_NOTE)",
         false;
}

}  // namespace kron
