//! `index.html`: every sheet with its title and caption, in the lecture's order.

use crate::FigureSpec;

/// The page for `figures`, each paired with its sheet's file name (relative to the page).
pub fn index(figures: &[(&FigureSpec, String)]) -> String {
    let mut s = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>illume: the lighting lecture in pictures</title>\n<style>\n\
         body { background: #111; color: #ddd; font-family: sans-serif; max-width: 1400px; margin: 2em auto; }\n\
         figure { margin: 2em 0; } img { max-width: 100%; image-rendering: pixelated; }\n\
         figcaption { margin-top: 0.5em; line-height: 1.4; } h2 { color: #fd9; }\n\
         </style>\n</head>\n<body>\n<h1>The lighting lecture in pictures</h1>\n\
         <p>Rendered by <code>illume gallery</code>; each panel's label gives its parameters.</p>\n",
    );
    for (i, (spec, file)) in figures.iter().enumerate() {
        s += &format!(
            "<figure id=\"{id}\">\n<h2>{n}. {title}</h2>\n<img src=\"{file}\" alt=\"{title}\">\n\
             <figcaption>{caption}</figcaption>\n</figure>\n",
            id = escape(spec.id),
            n = i + 1,
            title = escape(spec.title),
            file = escape(file),
            caption = escape(spec.caption),
        );
    }
    s += "</body>\n</html>\n";
    s
}

/// `&`, `<`, `>` and `"` as HTML entities.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_and_lists_in_order() {
        assert_eq!(escape("a < b & \"c\""), "a &lt; b &amp; &quot;c&quot;");
        let figs: Vec<_> = crate::FIGURES.iter().map(|f| (f, format!("{}.png", f.id))).collect();
        let page = index(&figs);
        let mut last = 0;
        for f in crate::FIGURES {
            let at = page.find(&format!("src=\"{}.png\"", f.id)).unwrap();
            assert!(at > last, "{} out of order", f.id);
            last = at;
        }
        assert!(page.ends_with("</body>\n</html>\n"));
    }
}
