//! Identifiers of generated code: every parameter and local gets a name that no other name,
//! keyword or built-in of any of the four target languages can take.
//!
//! Names are handed out in one place, after the whole function is built: the parameters first
//! (so a symbol keeps the name the user wrote whenever that name is free), then the sin/cos
//! locals, then the nested form's intermediate quantities. A name already taken gets a numeric
//! suffix until it is free, so the assignment is injective by construction.

use std::collections::BTreeSet;

/// Keywords and built-ins of C99 (with `<math.h>`'s object-like macros), Python 3, Rust and
/// MATLAB/Octave, and the names the generated code itself uses (`q`, `qd`, `out`, `w`, `t`,
/// `math`, `sin`, `cos`, `zeros`, `par`, the functions' own names). A user symbol of one of these names
/// becomes a parameter with a suffix.
const RESERVED: &[&str] = &[
    // The generated code's own names.
    "q",
    "qd",
    "out",
    "w",
    "t",
    "math",
    "omega",
    "energy",
    "qdd",
    "tau",
    "M",
    "G",
    "C",
    "dynamics",
    "inverse_dynamics",
    "mass_matrix",
    "gravity",
    "coriolis",
    "velocity_terms",
    "cqd",
    "parameters",
    "par",
    "sin",
    "cos",
    "zeros",
    // C99 keywords.
    "auto",
    "break",
    "case",
    "char",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extern",
    "float",
    "for",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "struct",
    "switch",
    "typedef",
    "union",
    "unsigned",
    "void",
    "volatile",
    "bool",
    "true",
    "false",
    // <math.h> and <stdio.h> object-like macros a parameter name would be replaced by.
    "NAN",
    "INFINITY",
    "HUGE_VAL",
    "HUGE_VALF",
    "HUGE_VALL",
    "M_PI",
    "M_PI_2",
    "M_PI_4",
    "M_E",
    "M_1_PI",
    "M_2_PI",
    "M_2_SQRTPI",
    "M_SQRT2",
    "M_SQRT1_2",
    "M_LN2",
    "M_LN10",
    "M_LOG2E",
    "M_LOG10E",
    "FP_NAN",
    "FP_INFINITE",
    "FP_ZERO",
    "FP_SUBNORMAL",
    "FP_NORMAL",
    "FP_ILOGB0",
    "FP_ILOGBNAN",
    "FP_FAST_FMA",
    "FP_FAST_FMAF",
    "FP_FAST_FMAL",
    "MATH_ERRNO",
    "MATH_ERREXCEPT",
    "math_errhandling",
    "errno",
    "NULL",
    "EOF",
    "DOMAIN",
    "SING",
    "OVERFLOW",
    "UNDERFLOW",
    "TLOSS",
    "PLOSS",
    "complex",
    "imaginary",
    "I",
    "assert",
    "stdin",
    "stdout",
    "stderr",
    // Python 3 keywords, soft keywords and the constants.
    "False",
    "None",
    "True",
    "and",
    "as",
    "async",
    "await",
    "class",
    "def",
    "del",
    "elif",
    "except",
    "finally",
    "from",
    "global",
    "import",
    "in",
    "is",
    "lambda",
    "nonlocal",
    "not",
    "or",
    "pass",
    "raise",
    "try",
    "while",
    "with",
    "yield",
    "match",
    "type",
    "print",
    "len",
    "abs",
    "list",
    "range",
    "float",
    "int",
    "__builtins__",
    // Rust strict and reserved keywords, and the primitive types.
    "Self",
    "abstract",
    "become",
    "box",
    "crate",
    "dyn",
    "final",
    "fn",
    "gen",
    "impl",
    "let",
    "loop",
    "macro",
    "mod",
    "move",
    "mut",
    "override",
    "priv",
    "pub",
    "ref",
    "self",
    "super",
    "trait",
    "typeof",
    "unsafe",
    "unsized",
    "use",
    "virtual",
    "where",
    "f32",
    "f64",
    "i8",
    "i16",
    "i32",
    "i64",
    "i128",
    "isize",
    "u8",
    "u16",
    "u32",
    "u64",
    "u128",
    "usize",
    "str",
    "String",
    "Vec",
    "Option",
    "Some",
    "Ok",
    "Err",
    "Result",
    // JavaScript's reserved words, its literals and the globals the generated code or a page
    // around it uses.
    "await",
    "catch",
    "class",
    "debugger",
    "delete",
    "export",
    "extends",
    "finally",
    "function",
    "implements",
    "import",
    "instanceof",
    "interface",
    "new",
    "null",
    "package",
    "private",
    "protected",
    "public",
    "super",
    "this",
    "throw",
    "try",
    "typeof",
    "var",
    "with",
    "yield",
    "arguments",
    "eval",
    "undefined",
    "NaN",
    "Infinity",
    "Math",
    "module",
    "exports",
    "require",
    "globalThis",
    "window",
    "document",
    "console",
    "Object",
    "Array",
    "Number",
    "frames",
    // MATLAB and Octave keywords, and the built-ins a name would shadow.
    "catch",
    "classdef",
    "elseif",
    "end",
    "function",
    "otherwise",
    "parfor",
    "persistent",
    "spmd",
    "endfunction",
    "endif",
    "endfor",
    "endwhile",
    "endswitch",
    "end_try_catch",
    "unwind_protect",
    "unwind_protect_cleanup",
    "end_unwind_protect",
    "until",
    "methods",
    "properties",
    "events",
    "enumeration",
    "arguments",
    "ans",
    "nargin",
    "nargout",
    "varargin",
    "varargout",
    "pi",
    "i",
    "j",
    "e",
    "eps",
    "Inf",
    "inf",
    "NaN",
    "nan",
    "disp",
    "printf",
];

/// MATLAB truncates identifiers past 63 characters (`namelengthmax`), so no name is longer.
const MAX_LEN: usize = 63;

/// Hands out identifiers, each at most once.
#[derive(Clone)]
pub(super) struct Names {
    taken: BTreeSet<String>,
    /// The next suffix to try for each stem, so that the k-th `t5` is found in one step.
    next: std::collections::BTreeMap<String, u32>,
}

impl Names {
    pub(super) fn new() -> Names {
        Names {
            taken: RESERVED.iter().map(|s| (*s).to_owned()).collect(),
            next: std::collections::BTreeMap::new(),
        }
    }

    /// An identifier for `want`: `want` itself when it is free, else `want_2`, `want_3`, …
    /// `want` must be `[A-Za-z][A-Za-z0-9_]*`.
    pub(super) fn fresh(&mut self, want: &str) -> String {
        debug_assert!(want.starts_with(|c: char| c.is_ascii_alphabetic()));
        if want.len() <= MAX_LEN && self.taken.insert(want.to_owned()) {
            return want.to_owned();
        }
        let base = &want[..want.len().min(MAX_LEN - 8)];
        let start = self.next.get(base).copied().unwrap_or(2);
        let (n, name) = (start..)
            .map(|n| (n, format!("{base}_{n}")))
            .find(|(_, name)| self.taken.insert(name.clone()))
            .expect("some suffix is free");
        self.next.insert(base.to_owned(), n + 1);
        name
    }

    /// A parameter's identifier for the symbol `name` of the file (`[A-Za-z_][A-Za-z0-9_]*`):
    /// the name itself where every target takes it, else a mangled form. A leading underscore
    /// is refused by MATLAB and reserved in C (`_Bool`, `__x`), so `_x` becomes `p_x`.
    pub(super) fn parameter(&mut self, name: &str) -> String {
        if name.starts_with('_') {
            self.fresh(&format!("p{name}"))
        } else {
            self.fresh(name)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_never_repeat_and_avoid_every_reserved_word() {
        let mut names = Names::new();
        assert_eq!(names.parameter("beta"), "beta");
        assert_eq!(names.parameter("q"), "q_2");
        assert_eq!(names.parameter("q_2"), "q_2_2");
        assert_eq!(names.parameter("_x"), "p_x");
        assert_eq!(names.parameter("p_x"), "p_x_2");
        assert_eq!(names.fresh("s_beta"), "s_beta");
        assert_eq!(names.fresh("s_beta"), "s_beta_2");
        let long = "a".repeat(64);
        let first = names.parameter(&long);
        assert!(first.len() <= MAX_LEN, "{first}");
        let second = names.parameter(&long);
        assert_ne!(first, second);
        assert!(second.len() <= MAX_LEN, "{second}");
        for word in RESERVED {
            if word.starts_with(|c: char| c.is_ascii_alphabetic()) {
                assert_ne!(names.fresh(word), *word);
            }
        }
    }
}
