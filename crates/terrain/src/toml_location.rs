//! Where in a TOML source an error lies: line, column and key, for messages that name the
//! file, field and line. Shared by the terrain and scenario loaders.

/// 1-based line and column of a byte offset in `src`.
pub(crate) fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let before = &src.as_bytes()[..offset];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let col = offset
        - before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |p| p + 1)
        + 1;
    (line, col)
}

/// The key at the start of the line holding `offset` (`a` in `a = 1`, `x.y` in `[x.y]`).
pub(crate) fn key_at(src: &str, offset: usize) -> String {
    let offset = offset.min(src.len());
    let start = src[..offset].rfind('\n').map_or(0, |p| p + 1);
    let end = src[offset..].find('\n').map_or(src.len(), |p| offset + p);
    let line = src[start..end].trim();
    if let Some(eq) = line.find('=') {
        line[..eq].trim().to_string()
    } else {
        line.trim_matches(|c| c == '[' || c == ']')
            .trim()
            .to_string()
    }
}
