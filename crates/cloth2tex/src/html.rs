//! Small pieces of HTML shared by the pages: escaping, links, the style
//! sheet and the simple Markdown of reports.

/// `text` with the characters HTML gives a meaning escaped (for element
/// content and quoted attribute values alike).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A relative link to `path` (a file name, or `folder/file`), each part
/// percent-encoded where URLs need it and then escaped for an attribute.
pub fn href(path: &str) -> String {
    let mut out = String::new();
    for b in path.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'~' | b'/' => out.push(b as char),
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    escape(&out)
}

/// The opening of a page titled `title`, its style sheet included; `head`
/// is added to the head as it is.
pub fn open(title: &str, head: &str) -> String {
    format!(
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width\">\n<title>{}</title>\n<style>{STYLE}</style>\n{head}</head>\n<body>\n",
        escape(title)
    )
}

/// A figure of the image at the relative path `file`, `width` pixels wide
/// where given.
pub fn figure(file: &str, caption: &str, width: Option<u32>) -> String {
    let width = width.map_or(String::new(), |w| format!(" width=\"{w}\""));
    format!("<figure><img src=\"{}\"{width} alt=\"{c}\"><figcaption>{c}</figcaption></figure>\n", href(file), c = escape(caption))
}

/// `bytes` in Base64 (RFC 4648, padded), as data URLs hold them.
pub fn base64(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let n = chunk.iter().enumerate().fold(0u32, |n, (i, &b)| n | u32::from(b) << (16 - 8 * i));
        for k in 0..4 {
            out.push(if k <= chunk.len() { DIGITS[(n >> (18 - 6 * k) & 63) as usize] as char } else { '=' });
        }
    }
    out
}

/// The end of a page.
pub const CLOSE: &str = "</body>\n</html>\n";

/// The HTML of the simple Markdown that reports are written in: `#` and
/// `##` headings, paragraphs and pipe tables (the first row a header).
pub fn from_markdown(md: &str) -> String {
    let mut out = String::new();
    let mut table: Vec<Vec<String>> = Vec::new();
    let flush = |table: &mut Vec<Vec<String>>, out: &mut String| {
        if table.is_empty() {
            return;
        }
        *out += "<table>\n";
        for (i, row) in table.drain(..).enumerate() {
            let cell = if i == 0 { "th" } else { "td" };
            *out += "<tr>";
            for c in row {
                *out += &format!("<{cell}>{}</{cell}>", escape(&c));
            }
            *out += "</tr>\n";
        }
        *out += "</table>\n";
    };
    for line in md.lines().map(str::trim) {
        if let Some(cells) = line.strip_prefix('|') {
            let row: Vec<String> = cells.trim_end_matches('|').split('|').map(|c| c.trim().to_string()).collect();
            // The separator row under the header holds only dashes.
            if !row.iter().all(|c| !c.is_empty() && c.chars().all(|ch| ch == '-' || ch == ':')) {
                table.push(row);
            }
            continue;
        }
        flush(&mut table, &mut out);
        if let Some(h) = line.strip_prefix("## ") {
            out += &format!("<h2>{}</h2>\n", escape(h));
        } else if let Some(h) = line.strip_prefix("# ") {
            out += &format!("<h1>{}</h1>\n", escape(h));
        } else if !line.is_empty() {
            out += &format!("<p>{}</p>\n", escape(line));
        }
    }
    flush(&mut table, &mut out);
    out
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;max-width:72em}\
figure{display:inline-block;margin:0 1em 1em 0;vertical-align:top}figure img{max-width:100%;border:1px solid #ddd}\
figcaption{font-size:.85em;color:#555}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}\
.review{background:#fff3d6;padding:.5em}.ok{background:#e3f5e1;padding:.5em}.failed{background:#fde2e2}\
.legend span{display:inline-block;width:1em;height:1em;vertical-align:middle;margin:0 .3em 0 1em;border:1px solid #999}\
.error{max-width:40em;overflow-wrap:anywhere}pre{white-space:pre-wrap;overflow-wrap:anywhere;background:#f4f4f4;padding:.5em}\
model-viewer{width:512px;height:512px;background:#fff;border:1px solid #ddd}";

/// What a page says beyond the garment itself.
#[derive(Clone, Debug, Default)]
pub struct Page {
    /// The command line that made the garment, shown as it is.
    pub command: Option<String>,
    /// Path or URL of `@google/model-viewer`'s module script: with it the
    /// page shows an interactive 3D view of `garment.glb`; without it, the
    /// turntable.
    pub viewer_js: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_and_odd_names_are_escaped() {
        assert_eq!(escape(r#"<a href="x">'&'</a>"#), "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;");
        assert_eq!(href("shirt 1/\"é\".png"), "shirt%201/%22%C3%A9%22.png");
    }

    #[test]
    fn base64_matches_the_rfc_examples() {
        let cases = [("", ""), ("f", "Zg=="), ("fo", "Zm8="), ("foo", "Zm9v"), ("foob", "Zm9vYg=="), ("fooba", "Zm9vYmE="), ("foobar", "Zm9vYmFy")];
        for (plain, coded) in cases {
            assert_eq!(base64(plain.as_bytes()), coded);
        }
    }

    #[test]
    fn markdown_headings_paragraphs_and_tables_become_html() {
        let md = "# Title\n\nSome <text>.\n\n| a | b |\n| --- | --- |\n| 1 | 2 |\n\n## Next\n";
        assert_eq!(
            from_markdown(md),
            "<h1>Title</h1>\n<p>Some &lt;text&gt;.</p>\n<table>\n<tr><th>a</th><th>b</th></tr>\n<tr><td>1</td><td>2</td></tr>\n</table>\n<h2>Next</h2>\n"
        );
    }
}
