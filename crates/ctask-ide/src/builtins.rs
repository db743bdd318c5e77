//! The checker's built-in predicates, samplers and planners, as the editor shows them:
//! they have no definition in any file, so hover and completion read the checker's tables.

use ctask_check::ctask::builtins::{BUILTIN_PLANNERS, BUILTIN_PREDICATES, BUILTIN_SAMPLERS, Kinds};

/// One built-in name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Builtin {
    pub name: &'static str,
    /// "built-in predicate", "built-in sampler", "built-in planner".
    pub kind: &'static str,
    pub signature: String,
    pub doc: &'static str,
}

fn kinds(k: Kinds) -> String {
    if k.is_empty() {
        return "hand".to_string();
    }
    k.iter().map(|k| k.as_str()).collect::<Vec<_>>().join(" | ")
}

/// Every built-in, predicates first.
pub fn all() -> Vec<Builtin> {
    let mut out = Vec::new();
    for p in BUILTIN_PREDICATES {
        let n = p.params.len();
        let params: Vec<String> = p
            .params
            .iter()
            .enumerate()
            .map(|(i, (name, k))| {
                let opt = if i + p.optional >= n { "?" } else { "" };
                format!("{name}{opt}: {}", kinds(k))
            })
            .collect();
        let measure = if p.measure { " < number" } else { "" };
        out.push(Builtin {
            name: p.name,
            kind: if p.measure {
                "built-in measure"
            } else {
                "built-in predicate"
            },
            signature: format!("{}({}){measure}", p.name, params.join(", ")),
            doc: p.doc,
        });
    }
    for s in BUILTIN_SAMPLERS {
        let mut params: Vec<String> = s
            .params
            .iter()
            .map(|(name, k)| format!("{name}: {}", kinds(k)))
            .collect();
        params.extend(s.options.iter().map(|(name, _, required)| {
            let opt = if *required { "" } else { "?" };
            format!("{name}{opt}: …")
        }));
        out.push(Builtin {
            name: s.name,
            kind: "built-in sampler",
            signature: format!("{}({})", s.name, params.join(", ")),
            doc: s.doc,
        });
    }
    for p in BUILTIN_PLANNERS {
        out.push(Builtin {
            name: p.name,
            kind: "built-in planner",
            signature: format!("via {}", p.name),
            doc: p.doc,
        });
    }
    out
}

/// The built-in of this name, if there is one.
pub fn find(name: &str) -> Option<Builtin> {
    all().into_iter().find(|b| b.name == name)
}
