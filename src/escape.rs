//! Text from a mechanism file made safe for the place it is shown: a terminal, Markdown, XML
//! (SVG), or a comment in generated code. (LaTeX has its own, `render::latex::escape`.)

use std::borrow::Cow;

/// Characters that change what a reader sees without being seen: C0 and C1 controls (ESC
/// starts terminal escape sequences), line and paragraph separators, zero-width characters,
/// bidirectional overrides and isolates ("Trojan Source"), the byte-order mark, and the
/// noncharacters (U+FDD0–U+FDEF and the last two code points of every plane: U+FFFE and
/// U+FFFF are not XML 1.0 characters, so an SVG holding one is not XML).
pub fn is_invisible(c: char) -> bool {
    let noncharacter = matches!(c, '\u{fdd0}'..='\u{fdef}') || u32::from(c) & 0xfffe == 0xfffe;
    noncharacter
        || matches!(c,
        '\u{0}'..='\u{1f}'
        | '\u{7f}'..='\u{9f}'
        | '\u{ad}'
        | '\u{61c}'
        | '\u{180e}'
        | '\u{200b}'..='\u{200f}'
        | '\u{2028}'..='\u{202e}'
        | '\u{2060}'..='\u{2064}'
        | '\u{2066}'..='\u{206f}'
        | '\u{feff}'
        | '\u{fff9}'..='\u{fffb}')
}

/// `text` with every invisible character written as `\u{1b}`, so it shows as what it is.
pub fn visible(text: &str) -> Cow<'_, str> {
    if !text.chars().any(is_invisible) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if is_invisible(c) {
            out += &format!("\\u{{{:x}}}", u32::from(c));
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// `text` for a terminal, lines kept: every invisible character but the newline written as
/// `\u{1b}`. Everything dhomega prints to standard error passes through it, so no path,
/// argument or name can move the cursor, retitle the window or recolour the screen.
pub fn terminal(text: &str) -> Cow<'_, str> {
    if !text.chars().any(|c| is_invisible(c) && c != '\n') {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for line in text.split_inclusive('\n') {
        let (body, end) = match line.strip_suffix('\n') {
            Some(body) => (body, "\n"),
            None => (line, ""),
        };
        out += &visible(body);
        out += end;
    }
    Cow::Owned(out)
}

/// `text` as literal Markdown inline text (never at the start of a line): every character
/// that can open markup there (emphasis, code, links, tables, math, a heading's closing `#`)
/// is escaped, and `<` `>` `&` become entities, so a name such as `<img src=x onerror=…>` or
/// `[x](javascript:…)` is shown, never run or linked.
pub fn markdown(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 8);
    for c in visible(text).chars() {
        match c {
            '<' => out += "&lt;",
            '>' => out += "&gt;",
            '&' => out += "&amp;",
            '\\' | '`' | '*' | '_' | '[' | ']' | '#' | '|' | '~' | '$' => {
                out.push('\\');
                out.push(c);
            }
            c => out.push(c),
        }
    }
    out
}

/// `text` for a comment line of generated code: visible, on one line, and unable to open or
/// close a C block comment (`*/` is written `* /`, `/*` as `/ *`).
pub fn comment(text: &str) -> String {
    visible(text).replace("*/", "* /").replace("/*", "/ *")
}

/// `text` as XML character data or a quoted attribute value (SVG, HTML): the five markup
/// characters become entities and invisible characters their `\u{..}` spelling (XML 1.0 forbids
/// most controls outright), so no name can close an element or open a `<script>`.
pub fn xml(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 8);
    for c in visible(text).chars() {
        match c {
            '<' => out += "&lt;",
            '>' => out += "&gt;",
            '&' => out += "&amp;",
            '"' => out += "&quot;",
            '\'' => out += "&#39;",
            c => out.push(c),
        }
    }
    out
}

/// `text` for a `%` comment line of LaTeX: visible, so a newline cannot end the comment.
pub fn latex_comment(text: &str) -> String {
    visible(text).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hostile_names_are_shown_not_obeyed() {
        assert_eq!(visible("arm\u{1b}[31m"), "arm\\u{1b}[31m");
        assert_eq!(visible("x\nimport os"), "x\\u{a}import os");
        assert_eq!(visible("a\u{202e}b"), "a\\u{202e}b");
        assert_eq!(visible("PUMA 560 (Corke)"), "PUMA 560 (Corke)");
        assert_eq!(comment("x */ int evil; /*"), "x * / int evil; / *");
        assert_eq!(
            xml("</title><script>alert('x')</script>&\u{1b}"),
            "&lt;/title&gt;&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;&amp;\\u{1b}"
        );
        assert_eq!(
            latex_comment("a\n\\end{document}"),
            "a\\u{a}\\end{document}"
        );
        assert_eq!(
            markdown("<img src=x onerror=alert(1)> [a](javascript:x) *b*"),
            "&lt;img src=x onerror=alert(1)&gt; \\[a\\](javascript:x) \\*b\\*"
        );
    }
}

/// `text` as a TOML basic string, quotes included: `"` and `\` escaped, and every control
/// or invisible character written as its `\uXXXX` (or `\UXXXXXXXX`) escape, so that no name
/// can end the string or the line.
pub fn toml_string(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out += "\\\"",
            '\\' => out += "\\\\",
            '\n' => out += "\\n",
            '\t' => out += "\\t",
            c if (c.is_control() || is_invisible(c)) && (c as u32) <= 0xffff => {
                out += &format!("\\u{:04x}", c as u32)
            }
            c if c.is_control() || is_invisible(c) => out += &format!("\\U{:08x}", c as u32),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod toml_tests {
    /// Every string, escaped, reads back through the toml crate as itself.
    #[test]
    fn toml_strings_read_back_as_written() {
        for text in [
            "ur5",
            "a \"quoted\" \\ name",
            "two\nlines\tand a tab",
            "bidi \u{202e} and zero width \u{200b}",
            "a tag \u{e0001} past the BMP",
            "nul \u{0} and escape \u{1b}[31m",
        ] {
            let document = format!("name = {}\n", super::toml_string(text));
            let table =
                toml::de::DeTable::parse(&document).unwrap_or_else(|e| panic!("{document}: {e}"));
            let value = table.get_ref().get("name").map(|v| v.get_ref());
            match value {
                Some(toml::de::DeValue::String(s)) => assert_eq!(s.as_ref(), text, "{document}"),
                other => panic!("{document}: {other:?}"),
            }
            assert!(!document.trim_end().contains('\n'), "{document}");
        }
    }
}
