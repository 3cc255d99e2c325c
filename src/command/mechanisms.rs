//! `dhomega mechanisms`: the shipped mechanisms, one line each.

use super::{Error, load_shown};

/// `dhomega mechanisms`: one line per shipped mechanism.
pub fn list_mechanisms() -> Result<String, Error> {
    let mut out = String::new();
    for s in crate::library::SHIPPED {
        let mech = load_shown(s.name.to_owned(), s.text.as_bytes().to_vec())?;
        out += &format!(
            "{:<24} {:>2} links  {:<8}  {}\n",
            s.name,
            mech.len(),
            mech.convention().name(),
            mech.name().unwrap_or("")
        );
    }
    Ok(out)
}
