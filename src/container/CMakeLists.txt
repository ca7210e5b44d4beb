# cspz_container: the .cspz file (doc/format.md): header, blocks, metadata, index, footer, and the
# raw codec that stores blocks as they are. It does not look inside other codecs' blocks.
# json_fields: typed fields read out of JSON with clear errors, for the metadata here and for the
# robot models' documents.
# describe: the summary of a file that `cspz info --json` prints (cspz/describe.h).
cspz_module(cspz_container SOURCES format.cpp metadata.cpp container_writer.cpp container_reader.cpp raw_codec.cpp
            json_fields.cpp limits.cpp describe.cpp PUBLIC cspz_core cspz_io ${CSPZ_JSON} PRIVATE xxhash)
target_compile_definitions(cspz_container PRIVATE CSPZ_VERSION="${CSPZ_VERSION}")
