# The Rust binding's tests: `cargo test --offline` with the cargo on PATH (rustup or Debian's;
# scripts/deps test installs Debian's rustc and cargo when there is none), and again with
# Debian 12's rustc 1.63 when it is installed beside a newer one (the oldest toolchain the
# crates support). Target directories live in the build tree; the source tree stays clean.
find_program(MLOD_CARGO cargo)
if(NOT MLOD_CARGO)
  message(WARNING "bindings/rust: cargo not found (scripts/deps test installs it); its tests are not registered")
  return()
endif()
set(manifest ${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml)
set(rust_env ${MLOD_BINDING_TEST_ENV} "LD_LIBRARY_PATH=$<TARGET_FILE_DIR:mlod>")
add_test(NAME "bindings: rust"
  COMMAND ${MLOD_CARGO} test --offline --quiet --manifest-path ${manifest})
set_tests_properties("bindings: rust" PROPERTIES
  ENVIRONMENT "${rust_env};CARGO_TARGET_DIR=${CMAKE_CURRENT_BINARY_DIR}/target"
  FIXTURES_REQUIRED "${MLOD_BINDING_TEST_FIXTURES}")
get_filename_component(cargo_real ${MLOD_CARGO} REALPATH)
if(EXISTS /usr/bin/cargo AND EXISTS /usr/bin/rustc AND NOT cargo_real STREQUAL "/usr/bin/cargo")
  add_test(NAME "bindings: rust (Debian rustc)"
    COMMAND /usr/bin/cargo test --offline --quiet --manifest-path ${manifest})
  set_tests_properties("bindings: rust (Debian rustc)" PROPERTIES
    ENVIRONMENT "${rust_env};CARGO_TARGET_DIR=${CMAKE_CURRENT_BINARY_DIR}/target-debian;RUSTC=/usr/bin/rustc;RUSTDOC=/usr/bin/rustdoc"
    FIXTURES_REQUIRED "${MLOD_BINDING_TEST_FIXTURES}")
endif()
