pub fn run(_l: crate::course::Loaded, _p: Option<std::path::PathBuf>) -> std::io::Result<()> { Ok(()) }
