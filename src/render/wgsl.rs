//! The shaders as the GPU is handed them: each WGSL source with its line
//! comments and its lines' indentation stripped at compile time, so that
//! the shaders' documentation costs the wasm nothing (the sources here
//! keep it). WGSL has no string literals, so `//` starts a comment
//! wherever it stands; the shaders use no block comments.

const fn blank(c: u8) -> bool {
    c == b' ' || c == b'\t' || c == b'\r'
}

/// Writes `source` into `out` with every line's comment, leading and
/// trailing blanks removed and empty lines dropped, and returns its
/// length; with an empty `out`, only measures it.
pub const fn strip(source: &[u8], out: &mut [u8]) -> usize {
    let write = !out.is_empty();
    let (mut i, mut n) = (0, 0);
    while i < source.len() {
        let mut end = i;
        while end < source.len() && source[end] != b'\n' {
            end += 1;
        }
        let mut code = i;
        while code < end && !(source[code] == b'/' && code + 1 < end && source[code + 1] == b'/') {
            code += 1;
        }
        let mut start = i;
        while start < code && blank(source[start]) {
            start += 1;
        }
        while code > start && blank(source[code - 1]) {
            code -= 1;
        }
        if code > start {
            let mut k = start;
            while k < code {
                if write {
                    out[n] = source[k];
                }
                n += 1;
                k += 1;
            }
            if write {
                out[n] = b'\n';
            }
            n += 1;
        }
        i = end + 1;
    }
    n
}

/// The WGSL files named (relative to the calling file), joined and
/// stripped ([`strip`]), as a `&'static str` made at compile time.
macro_rules! wgsl {
    ($($file:literal),+ $(,)?) => {{
        const SOURCE: &[u8] = concat!($(include_str!($file), "\n"),+).as_bytes();
        const LENGTH: usize = $crate::render::wgsl::strip(SOURCE, &mut []);
        const STRIPPED: [u8; LENGTH] = {
            let mut out = [0u8; LENGTH];
            $crate::render::wgsl::strip(SOURCE, &mut out);
            out
        };
        const TEXT: &str = match core::str::from_utf8(&STRIPPED) {
            Ok(text) => text,
            Err(_) => panic!("WGSL sources are UTF-8"),
        };
        TEXT
    }};
}
pub(crate) use wgsl;

#[cfg(test)]
mod tests {
    use super::strip;

    fn stripped(source: &str) -> String {
        let mut out = vec![0; strip(source.as_bytes(), &mut [])];
        strip(source.as_bytes(), &mut out);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn comments_and_indentation_go_and_code_stays() {
        let source =
            "// The face.\nstruct U {\n    a: f32, // its a\n\n\tb: f32,   \n};\n  let x = 1.0 / 2.0; // half\n//\n";
        assert_eq!(stripped(source), "struct U {\na: f32,\nb: f32,\n};\nlet x = 1.0 / 2.0;\n");
        assert_eq!(stripped(""), "");
        assert_eq!(stripped("a\r\n"), "a\n", "a CRLF line's CR goes too");
        // Every shader keeps every line of code, and loses its comments.
        let face = include_str!("face.wgsl");
        let code = face.lines().filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with("//")).count();
        let out = stripped(face);
        assert_eq!(out.lines().count(), code);
        assert!(!out.contains("//") && out.contains("@fragment") && out.len() < face.len());
    }
}
