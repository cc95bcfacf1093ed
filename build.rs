fn main() {
    // Lets `cargo test --features python` find libpython at run time.
    if std::env::var_os("CARGO_FEATURE_PYTHON").is_some() {
        pyo3_build_config::add_libpython_rpath_link_args();
    }
}
