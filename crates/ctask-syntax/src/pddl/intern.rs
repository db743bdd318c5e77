//! PDDL names as symbols for the parser: lower-cased (PDDL ignores case), one shared
//! allocation per distinct name.

use super::ast::Sym;
use super::hash::FastMap;

/// Every distinct name seen so far, by its lower-cased text.
#[derive(Debug, Default)]
pub(crate) struct Symbols {
    map: FastMap<String, Sym>,
    /// The lower-cased copy of a name that needs folding, reused from name to name.
    scratch: String,
}

impl Symbols {
    /// The symbol of the name `raw`, lower-cased. Most PDDL is already lower case: only a
    /// name that needs folding is copied before it is looked up.
    pub(crate) fn intern(&mut self, raw: &str) -> Sym {
        let key = if raw.bytes().any(|b| b.is_ascii_uppercase()) {
            self.scratch.clear();
            self.scratch
                .extend(raw.chars().map(|c| c.to_ascii_lowercase()));
            self.scratch.as_str()
        } else {
            raw
        };
        if let Some(s) = self.map.get(key) {
            return s.clone();
        }
        let s = Sym::new(key);
        self.map.insert(key.to_string(), s.clone());
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_spelling_of_a_name_is_one_symbol() {
        let mut s = Symbols::default();
        let a = s.intern("next-to");
        let b = s.intern("Next-TO");
        assert_eq!(a.as_str(), "next-to");
        assert_eq!(a, b);
        assert!(std::ptr::eq(a.as_str(), b.as_str()), "one allocation");
        assert_eq!(s.intern("On").as_str(), "on");
    }
}
