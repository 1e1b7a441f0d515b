//! A self-contained HTML report: headings, paragraphs, tables and figures, with inline CSS and
//! no script. Figures and links may only point at relative paths inside the report's folder
//! (no `..`, no absolute path, no URL scheme), so the folder can be moved or zipped whole;
//! [`Report::links`] lists every file the report references.
//!
//! ```
//! use fusionnav_viz::report::Report;
//! let mut r = Report::new("fusionnav demo");
//! r.heading("Global planning");
//! r.paragraph("Conventional vs improved A*.");
//! r.table(&["method", "length/m"], vec![vec!["A*".into(), "13.90".into()]]);
//! r.image("search-10x10.svg", "Figure 7 (a)").unwrap();
//! assert!(r.image("../secret.png", "no").is_err());
//! assert!(r.image("https://example.com/a.png", "no").is_err());
//! let html = r.to_html();
//! assert!(html.starts_with("<!DOCTYPE html>") && html.contains(r#"src="search-10x10.svg""#));
//! assert_eq!(r.links(), vec!["search-10x10.svg"]);
//! ```

use crate::{escape, VizError};
use std::fmt::Write as _;
use std::path::Path;

#[derive(Clone, Debug)]
enum Block {
    Heading(String),
    Paragraph(String),
    Pre(String),
    Table {
        header: Vec<String>,
        rows: Vec<Vec<String>>,
    },
    Image {
        src: String,
        caption: String,
        link: Option<String>,
    },
    Link {
        href: String,
        text: String,
    },
}

/// An HTML report, built block by block.
#[derive(Clone, Debug)]
pub struct Report {
    title: String,
    blocks: Vec<Block>,
}

/// Whether `src` is a relative path that stays inside the report's folder.
fn is_local(src: &str) -> bool {
    !src.is_empty()
        && !src.contains(':')
        && !src.starts_with('/')
        && !src.starts_with('\\')
        && !src.contains('\\')
        && !src.contains('"')
        && src.split('/').all(|part| !part.is_empty() && part != "..")
}

fn check(src: &str) -> Result<(), VizError> {
    if is_local(src) {
        Ok(())
    } else {
        Err(VizError::Link(src.to_string()))
    }
}

impl Report {
    /// An empty report with this title.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            blocks: Vec::new(),
        }
    }

    /// A section heading.
    pub fn heading(&mut self, text: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Heading(text.into()));
        self
    }

    /// A paragraph of text (escaped).
    pub fn paragraph(&mut self, text: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Paragraph(text.into()));
        self
    }

    /// Preformatted text (escaped), e.g. a command line.
    pub fn pre(&mut self, text: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Pre(text.into()));
        self
    }

    /// A table; rows shorter than the header are padded with blank cells.
    pub fn table(&mut self, header: &[&str], rows: Vec<Vec<String>>) -> &mut Self {
        self.blocks.push(Block::Table {
            header: header.iter().map(|h| h.to_string()).collect(),
            rows,
        });
        self
    }

    /// A figure: the image file `src` (relative, inside the report's folder) with a caption.
    pub fn image(&mut self, src: &str, caption: impl Into<String>) -> Result<&mut Self, VizError> {
        check(src)?;
        self.blocks.push(Block::Image {
            src: src.to_string(),
            caption: caption.into(),
            link: None,
        });
        Ok(self)
    }

    /// A figure as [`image`](Self::image), its caption followed by a link to another file
    /// (e.g. the PNG version of an SVG figure).
    pub fn image_with_link(
        &mut self,
        src: &str,
        caption: impl Into<String>,
        link: &str,
    ) -> Result<&mut Self, VizError> {
        check(src)?;
        check(link)?;
        self.blocks.push(Block::Image {
            src: src.to_string(),
            caption: caption.into(),
            link: Some(link.to_string()),
        });
        Ok(self)
    }

    /// A paragraph that is one link to a file (relative, inside the report's folder).
    pub fn link(&mut self, href: &str, text: impl Into<String>) -> Result<&mut Self, VizError> {
        check(href)?;
        self.blocks.push(Block::Link {
            href: href.to_string(),
            text: text.into(),
        });
        Ok(self)
    }

    /// Every file the report references, in order of appearance, without repeats.
    pub fn links(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for b in &self.blocks {
            let refs: Vec<&str> = match b {
                Block::Image { src, link, .. } => std::iter::once(src.as_str())
                    .chain(link.as_deref())
                    .collect(),
                Block::Link { href, .. } => vec![href.as_str()],
                _ => Vec::new(),
            };
            for s in refs {
                if !out.contains(&s) {
                    out.push(s);
                }
            }
        }
        out
    }

    /// The report as an HTML document.
    pub fn to_html(&self) -> String {
        let mut o = String::new();
        let _ = write!(
            o,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n\
             <style>\nbody {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }}\n\
             table {{ border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 14px; }}\n\
             th, td {{ border: 1px solid #ccc; padding: 3px 8px; text-align: right; }}\n\
             th:first-child, td:first-child {{ text-align: left; }}\n\
             th {{ background: #f0f0f0; }}\n\
             figure {{ display: inline-block; margin: 0.5em 1em 1em 0; vertical-align: top; }}\n\
             figure img {{ max-width: 100%; border: 1px solid #ddd; }}\n\
             figcaption {{ font-size: 13px; color: #555; max-width: 560px; }}\n\
             pre {{ background: #f6f6f6; padding: 0.5em; }}\n</style>\n</head>\n<body>\n<h1>{}</h1>\n",
            escape(&self.title),
            escape(&self.title)
        );
        for b in &self.blocks {
            match b {
                Block::Heading(t) => {
                    let _ = writeln!(o, "<h2>{}</h2>", escape(t));
                }
                Block::Paragraph(t) => {
                    let _ = writeln!(o, "<p>{}</p>", escape(t));
                }
                Block::Pre(t) => {
                    let _ = writeln!(o, "<pre>{}</pre>", escape(t));
                }
                Block::Table { header, rows } => {
                    o.push_str("<table>\n<tr>");
                    for h in header {
                        let _ = write!(o, "<th>{}</th>", escape(h));
                    }
                    o.push_str("</tr>\n");
                    for r in rows {
                        o.push_str("<tr>");
                        for i in 0..header.len().max(r.len()) {
                            let c = r.get(i).map(String::as_str).unwrap_or("");
                            let _ = write!(o, "<td>{}</td>", escape(c));
                        }
                        o.push_str("</tr>\n");
                    }
                    o.push_str("</table>\n");
                }
                Block::Link { href, text } => {
                    let _ = writeln!(o, "<p><a href=\"{href}\">{}</a></p>", escape(text));
                }
                Block::Image { src, caption, link } => {
                    let _ = write!(
                        o,
                        "<figure><img src=\"{src}\" alt=\"{}\"><figcaption>{}",
                        escape(caption).replace('"', "&quot;"),
                        escape(caption)
                    );
                    if let Some(l) = link {
                        let ext = l.rsplit('.').next().unwrap_or("file").to_uppercase();
                        let _ = write!(o, " (<a href=\"{l}\">{ext}</a>)");
                    }
                    o.push_str("</figcaption></figure>\n");
                }
            }
        }
        o.push_str("</body>\n</html>\n");
        o
    }

    /// Writes [`to_html`](Self::to_html) to `path`.
    pub fn save(&self, path: &Path) -> Result<(), VizError> {
        std::fs::write(path, self.to_html()).map_err(|e| VizError::Io(path.into(), e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_local_relative_paths() {
        for ok in ["a.svg", "figs/a.png", "a-b_c.1.svg"] {
            assert!(is_local(ok), "{ok}");
        }
        for bad in [
            "",
            "/etc/passwd",
            "../a.png",
            "a/../../b",
            "C:\\x.png",
            "http://x/a.png",
            "data:image/png;base64,",
            "a//b",
            "a\"b",
            "\\\\server\\x",
        ] {
            assert!(!is_local(bad), "{bad}");
        }
    }

    #[test]
    fn tables_escape_and_pad() {
        let mut r = Report::new("<t>");
        r.table(&["a", "b"], vec![vec!["x<y".into()]]);
        let h = r.to_html();
        assert!(h.contains("<td>x&lt;y</td><td></td>"));
        assert!(h.contains("<title>&lt;t&gt;</title>"));
    }
}
