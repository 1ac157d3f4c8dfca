# noisevsl_embed(<target> <symbol> <file>): links <file>'s bytes into <target> as
#   extern "C" const char <symbol>_begin[], <symbol>_end[];
# using the assembler's .incbin, so data files ship inside the program unchanged.
function(noisevsl_embed target symbol file)
  get_filename_component(abs "${file}" ABSOLUTE)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/embed_${symbol}.S")
  file(WRITE "${out}.in"
    "    .section .rodata\n"
    "    .global ${symbol}_begin\n"
    "    .global ${symbol}_end\n"
    "    .balign 16\n"
    "${symbol}_begin:\n"
    "    .incbin \"${abs}\"\n"
    "${symbol}_end:\n"
    "    .byte 0\n"
    "    .section .note.GNU-stack,\"\",@progbits\n")
  configure_file("${out}.in" "${out}" COPYONLY)
  set_source_files_properties("${out}" PROPERTIES OBJECT_DEPENDS "${abs}")
  target_sources(${target} PRIVATE "${out}")
endfunction()
