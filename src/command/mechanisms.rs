//! `dhomega mechanisms` (the shipped mechanisms, one line each, or JSON) and `dhomega show`
//! (one shipped mechanism's file).

use serde::Serialize;

use super::{Error, load_shown};

#[derive(Serialize)]
struct Entry<'a> {
    name: &'a str,
    title: Option<&'a str>,
    links: usize,
    convention: &'static str,
}

/// `dhomega mechanisms`: one line per shipped mechanism, or a JSON array with `json`.
pub fn list_mechanisms(json: bool) -> Result<String, Error> {
    let mut out = String::new();
    let mut entries = Vec::new();
    let mechs = crate::library::SHIPPED
        .iter()
        .map(|s| {
            Ok((
                s,
                load_shown(s.name.to_owned(), s.text.as_bytes().to_vec())?,
            ))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    for (s, mech) in &mechs {
        if json {
            entries.push(Entry {
                name: s.name,
                title: mech.name(),
                links: mech.len(),
                convention: mech.convention().name(),
            });
        } else {
            out += &format!(
                "{:<24} {:>2} links  {:<8}  {}\n",
                s.name,
                mech.len(),
                mech.convention().name(),
                mech.name().unwrap_or("")
            );
        }
    }
    if json {
        out = serde_json::to_string_pretty(&entries)
            .expect("the list holds only strings and numbers");
        out.push('\n');
    }
    Ok(out)
}

/// `dhomega show NAME`: the shipped file as it is, comments and sources included.
pub fn show(name: &str) -> Result<String, Error> {
    match crate::library::find(name) {
        Some(s) => Ok(s.text.to_owned()),
        None => Err(Error::UnknownName(name.to_owned())),
    }
}
