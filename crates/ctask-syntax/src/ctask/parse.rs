//! Parsing one item with the pest grammar (`grammar/ctask.pest`) and turning its pairs into
//! the typed syntax tree. Pest errors become diagnostics; this module never panics on input.

use ctask_index::cmp::CmpOp;
use pest::Parser as _;
use pest::iterators::Pair;

use super::ast::*;
use super::codes;
use crate::diagnostic::Diagnostic;
use crate::pddl::Diags;
use crate::pddl::hash::FastMap;
use crate::span::{FileId, Span};

#[derive(pest_derive::Parser)]
#[grammar = "../../../grammar/ctask.pest"]
struct Grammar;

type P<'i> = Pair<'i, Rule>;

/// Parses `text[start..end]` as one item. Spans are offsets into the whole `text`.
pub(crate) fn parse_item(
    file: FileId,
    text: &str,
    start: usize,
    end: usize,
    keyword: &str,
    keywords_inside: bool,
    diags: &mut Diags,
) -> Option<Item> {
    let src = &text[start..end];
    let rule = item_rule(keyword);
    let convert = |pairs: pest::iterators::Pairs<Rule>, diags: &mut Diags| {
        let mut c = Conv {
            file,
            text,
            base: start,
            diags,
        };
        pairs.into_iter().next().and_then(|p| c.item(p))
    };
    match Grammar::parse(rule, src) {
        Ok(pairs) => {
            if keywords_inside && reserved_name(file, start, &pairs, diags) {
                return None;
            }
            convert(pairs, diags)
        }
        Err(e) => {
            // What is kept of the item depends on pest's plain error only; the explanation
            // (a second parse with error detail) only words the diagnostic, so it is skipped
            // once the list is full and the diagnostic would be dropped anyway.
            let pos = error_offset(&e);
            let complete = ends_item(&e);
            if diags.is_full() {
                diags.count_dropped_error();
            } else {
                diags.push(syntax_error(file, text, start, src, rule, &e));
            }
            // Text after a complete item (a stray word, a second item on its line) should
            // not cost the item itself: parse the part before the error again.
            if complete
                && pos > 0
                && pos < src.len()
                && let Ok(pairs) = Grammar::parse(rule, &src[..pos])
                && !(keywords_inside && reserved_name(file, start, &pairs, diags))
            {
                return convert(pairs, diags);
            }
            None
        }
    }
}

/// The rule that parses one item of `keyword` (any item, for a word that starts none): the
/// splitter knows each item's keyword, so only that item's rule is tried.
fn item_rule(keyword: &str) -> Rule {
    use Rule::*;
    match keyword {
        "import" => item_import,
        "robot" => item_robot,
        "world" => item_world,
        "domain" => item_domain,
        "bind" => item_bind,
        "predicate" => item_predicate,
        "fact" => item_fact,
        "extern" => item_extern,
        "action" => item_action,
        "task" => item_task,
        _ => item,
    }
}

/// True when the item could end where the error is: what follows is not part of it.
fn ends_item(e: &pest::error::Error<Rule>) -> bool {
    matches!(
        &e.variant,
        pest::error::ErrorVariant::ParsingError { positives, .. }
            if positives.contains(&Rule::EOI)
    )
}

/// Reports every name in the parsed item spelled like an item keyword (the grammar's names
/// do not exclude them, see `ident` in `grammar/ctask.pest`). True when there was one: the
/// item then counts as not parsed, as for any other syntax error.
fn reserved_name(
    file: FileId,
    base: usize,
    pairs: &pest::iterators::Pairs<Rule>,
    diags: &mut Diags,
) -> bool {
    let mut found = false;
    for p in pairs.clone().flatten() {
        let name = match p.as_rule() {
            Rule::ident | Rule::name_arg => p.as_str(),
            // A call's name is the start of its text (the grammar makes no pair for it).
            Rule::call => &p.as_str()[..ident_len(p.as_str())],
            _ => continue,
        };
        if super::ITEM_KEYWORDS.contains(&name) {
            let start = p.as_span().start();
            diags.push(
                Diagnostic::error(
                    codes::MISPLACED_ITEM,
                    format!("`{name}` starts an item and cannot be used as a name"),
                    Span::new(file, base + start, base + start + name.len()),
                )
                .with_hint("item keywords (`action`, `task`, `world`, …) are reserved"),
            );
            found = true;
        }
    }
    found
}

/// Held while pest's error detail is on. The flag is process-wide (pest reads it when a
/// parse starts), so explanations take turns: one cannot turn it off under another, while a
/// plain parse that starts meanwhile only gets slower, never different.
static ERROR_DETAIL: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Where in the parsed text pest's error is.
fn error_offset(e: &pest::error::Error<Rule>) -> usize {
    match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((a, _)) => a,
    }
}

/// Builds the "expected …, found …" diagnostic for a pest error, re-parsing the item with
/// pest's error detail turned on to learn the farthest position reached and which literal
/// tokens (`{`, `=`, …) would fit there.
fn syntax_error(
    file: FileId,
    text: &str,
    base: usize,
    src: &str,
    rule: Rule,
    e: &pest::error::Error<Rule>,
) -> Diagnostic {
    let mut pos = error_offset(e);
    // A string that runs to the end of its line unclosed is the error, wherever pest gave up
    // after it: say so at its opening quote.
    if let Some(q) = super::split::unclosed_string(src, pos) {
        return Diagnostic::error(
            codes::SYNTAX,
            "this string is not closed on its line",
            Span::new(file, base + q, base + q + 1),
        )
        .with_hint(
            "a string ends with `\"` on the line where it starts; `\\\"` writes a quote in one",
        );
    }
    let mut rules: Vec<Rule> = Vec::new();
    if let pest::error::ErrorVariant::ParsingError { positives, .. } = &e.variant {
        rules.extend(positives.iter().copied());
    }
    let plain = rules.clone();
    let mut tokens: Vec<String> = Vec::new();
    // Error detail costs time, so it is only turned on to explain an error.
    if src.len() <= 1 << 20 {
        let detailed = {
            let _turn = ERROR_DETAIL
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            pest::set_error_detail(true);
            let e2 = Grammar::parse(rule, src).err();
            pest::set_error_detail(false);
            e2
        };
        if let Some(e2) = detailed
            && let Some(att) = e2.parse_attempts()
            && att.max_position >= pos
        {
            if att.max_position > pos {
                pos = att.max_position;
                rules.clear();
            }
            // A call's name makes no pair of its own (see `call` in the grammar): where a call
            // could go on with a letter, it could go on with a name. Where an action could
            // start, "an action" says so already.
            let letter = att
                .expected_tokens()
                .iter()
                .any(|t| t.to_string() == "a..z");
            let mut names = Vec::new();
            for cs in att.call_stacks() {
                if let Some(r) = cs.deepest.get_rule().or(cs.parent.as_ref()) {
                    if *r == Rule::call && letter {
                        names.push(rules.len());
                        rules.push(Rule::ident);
                    }
                    // Pest folds a rule's call stacks into the rule once it has four
                    // or more children that failed, so a body such as a world's may come
                    // back for an error inside it. It is expected only where it would
                    // start, and there the plain error names it too.
                    if BRACKETED.contains(r) && !plain.contains(r) {
                        continue;
                    }
                    rules.push(*r);
                }
            }
            if rules.iter().any(|r| ACTION_STARTS.contains(r)) {
                for i in names.into_iter().rev() {
                    rules.remove(i);
                }
            }
            // Pest does not name the token type, but displays a literal token as itself.
            for t in att.expected_tokens() {
                let token = t.to_string();
                // A character range (shown as `a..b`) is a lexical rule (spaces, comments,
                // name characters), never a token a user would type next.
                let chars: Vec<char> = token.chars().collect();
                if chars.len() == 4 && chars[1] == '.' && chars[2] == '.' {
                    continue;
                }
                let punctuation = !token.is_empty()
                    && token
                        .chars()
                        .all(|c| c.is_ascii_punctuation() && c != '"' && c != '\\');
                if punctuation && !matches!(token.as_str(), "//" | "/*" | "_" | "-") {
                    tokens.push(format!("`{token}`"));
                }
            }
        }
    }
    let mut expected: Vec<String> = Vec::new();
    let mut seen_action = false;
    let mut seen_cond = false;
    for r in &rules {
        if CONTINUED_BY_TOKENS.contains(r) {
            continue;
        }
        if ACTION_STARTS.contains(r) {
            if !std::mem::replace(&mut seen_action, true) {
                expected.push("an action".into());
            }
            continue;
        }
        if COND_STARTS.contains(r) {
            if !std::mem::replace(&mut seen_cond, true) {
                expected.push("a condition".into());
            }
            continue;
        }
        if let Some(d) = describe(*r)
            && !expected.iter().any(|x| x == d)
        {
            expected.push(d.to_string());
        }
    }
    for t in tokens {
        if !expected.contains(&t) {
            expected.push(t);
        }
    }
    let at = base + pos;
    let (found, span) = if pos >= src.len() {
        let at = base + src.trim_end().len();
        ("the end of the item".to_string(), Span::new(file, at, at))
    } else {
        found_at(file, text, at)
    };
    let what = match expected.len() {
        0 => "something else".to_string(),
        1 => expected[0].clone(),
        n if n <= 8 => format!("{} or {}", expected[..n - 1].join(", "), expected[n - 1]),
        _ => format!("{}, …", expected[..8].join(", ")),
    };
    let d = Diagnostic::error(
        codes::SYNTAX,
        format!("expected {what}, found {found}"),
        span,
    );
    match misspelt_block_keyword(text, at) {
        Some((start, word, keyword)) => {
            let span = Span::new(file, start, start + word.len());
            let mut d = d.with_suggestion(span, keyword);
            d.hint = Some(format!(
                "`{word}` is not a keyword: did you mean `{keyword}`?"
            ));
            d
        }
        None => d,
    }
}

/// The keywords that open a block with `{`.
const BLOCK_KEYWORDS: &[&str] = &["sequence", "parallel", "repeat", "checkpoint", "automaton"];

/// When the text at `at` is a `{` right after a word that is no keyword but a plausible
/// typo of one that opens a block (`sequnce {`), where that word starts, the word and the
/// keyword.
fn misspelt_block_keyword(text: &str, at: usize) -> Option<(usize, &str, &'static str)> {
    if !text.get(at..)?.starts_with('{') {
        return None;
    }
    let before = text.get(..at)?.trim_end();
    let start = before
        .rfind(|c: char| !(c.is_alphanumeric() || c == '_'))
        .map_or(0, |i| i + 1);
    let word = &before[start..];
    if word.is_empty() || BLOCK_KEYWORDS.contains(&word) {
        return None;
    }
    let keyword = crate::pddl::suggest::did_you_mean(word, BLOCK_KEYWORDS.iter().copied())?;
    Some((start, word, keyword))
}

/// The token at a byte offset, for "found …", and its span.
fn found_at(file: FileId, text: &str, at: usize) -> (String, Span) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let rest = &text[at..];
    let Some(c) = rest.chars().next() else {
        return ("end of file".into(), Span::new(file, at, at));
    };
    let len = if c.is_alphanumeric() || c == '_' {
        rest.find(|ch: char| !(ch.is_alphanumeric() || ch == '_' || ch == '-' || ch == '.'))
            .unwrap_or(rest.len())
    } else {
        c.len_utf8()
    };
    let len = len.min(40);
    let mut end = at + len;
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let shown: String = text[at..end].chars().take(24).collect();
    let shown = if c.is_control() && c != '\n' {
        format!("the character U+{:04X}", c as u32)
    } else if c == '\n' {
        "end of line".to_string()
    } else {
        format!("`{shown}`")
    };
    (
        shown,
        Span::new(file, at, end.max(at + c.len_utf8().min(text.len() - at))),
    )
}

/// Rules that begin an action expression: listed together as "an action" in messages.
const ACTION_STARTS: &[Rule] = &[
    Rule::action_kw,
    Rule::k_sequence,
    Rule::k_parallel,
    Rule::k_repeat,
    Rule::k_checkpoint,
    Rule::k_move,
    Rule::k_pose,
    Rule::k_poses,
    Rule::k_tsr,
    Rule::k_hand,
    Rule::k_attach,
    Rule::k_detach,
    Rule::k_set,
    Rule::k_plan,
    Rule::k_automaton,
    Rule::k_traverse,
    Rule::branch,
    Rule::sequence,
    Rule::parallel,
    Rule::repeat,
    Rule::checkpoint,
    Rule::move_to,
    Rule::pose,
    Rule::poses,
    Rule::tsr,
    Rule::hand_move,
    Rule::relative,
    Rule::attach,
    Rule::detach,
    Rule::plan,
    Rule::automaton,
    Rule::traverse,
];

/// Rules that start with a name or a keyword and go on with literal tokens (a call's `(`,
/// `,` and `)`). Pest names a rule that fails at its one first child by that child, so one of
/// these is named only for a token after its start, which the message lists itself.
const CONTINUED_BY_TOKENS: &[Rule] = &[Rule::call, Rule::set_fact, Rule::pred_call];

/// Rules that begin a condition.
const COND_STARTS: &[Rule] = &[
    Rule::k_not,
    Rule::k_true,
    Rule::k_false,
    Rule::cond,
    Rule::cond_and,
    Rule::cond_not,
];

/// Rules described by the bracket they open.
const BRACKETED: &[Rule] = &[
    Rule::world_body,
    Rule::robot_body,
    Rule::fields,
    Rule::pddl_block,
];

/// How a rule reads in "expected …".
fn describe(r: Rule) -> Option<&'static str> {
    use Rule::*;
    Some(match r {
        ident | path => "a name",
        number => "a number",
        string => "a string",
        range => "a range `lo..hi`",
        vector => "a vector `(…)`",
        list => "a list `[…]`",
        names => "a list of names `[…]`",
        shape | shape_kind => "a shape (`box`, `cylinder`, `sphere`, `capsule`)",
        // An argument's forms have no pair of their own: where it fails, or could go on, it is
        // "a value", as is the value after its `:`.
        value | arg | named | name_arg => "a value",
        field => "a field `name: value`",
        fields => "`{`",
        rotation => "a rotation (`yaw`, `rpy`, `quat`)",
        at => "`at`",
        import | k_import => "`import`",
        robot | k_robot => "`robot`",
        world | k_world => "`world`",
        domain | k_domain => "`domain`",
        bind | k_bind => "`bind`",
        predicate | k_predicate => "`predicate`",
        fact | k_fact => "`fact`",
        extern_decl | k_extern => "`extern`",
        action | k_action => "`action`",
        task | k_task => "`task`",
        urdf_src => "`=` or `from`",
        srdf_src | k_srdf => "`srdf`",
        collision | k_collision => "`collision`",
        collision_kind => "a collision model (`hulls`, `spheres`, `both`, `decomposed`)",
        fingers | k_fingers => "`fingers`",
        relative => "`approach` or `retreat`",
        k_approach => "`approach`",
        k_retreat => "`retreat`",
        k_along => "`along`",
        k_tool => "`tool`",
        robot_body | world_body => "`{`",
        base | k_base => "`base`",
        chain | k_chain => "`chain`",
        joint | k_joint => "`joint`",
        joint_kind => "a joint kind (`revolute`, `prismatic`, `fixed`)",
        axis | k_axis => "`axis`",
        axis_name => "an axis (`x`, `y`, `z`)",
        limit | k_limit => "`limit`",
        link | k_link => "`link`",
        hand | k_hand => "`hand`",
        hand_open | k_open => "`open`",
        hand_closed | k_closed => "`closed`",
        k_close => "`close`",
        hand_setting => "`open` or `close`",
        tcp | k_tcp => "`tcp`",
        group | k_group => "`group`",
        config | k_config => "`config`",
        gate_world => "`=`",
        robot_at => "`robot`",
        no_floor | k_floor => "`floor none`",
        k_none => "`none`",
        entity | entity_kind => "an entity (`surface`, `obstacle`, `object`, `region`)",
        on_surface | k_on => "`on`",
        class_tag | k_as => "`as`",
        pddl_file | k_file => "`file`",
        pddl_block => "`{`",
        k_pddl => "`pddl`",
        k_urdf => "`urdf`",
        k_planar => "`planar`",
        k_from => "`from`",
        k_at => "`at`",
        k_yaw => "`yaw`",
        k_rpy => "`rpy`",
        k_quat => "`quat`",
        k_gate_traversal => "`gate_traversal`",
        k_type | bind_type => "`type`",
        bind_pred => "`predicate`",
        bind_action => "`action`",
        bind_cost | k_cost => "`cost`",
        cost_sum | cost_product | cost_call | cost_name => "a measure such as `distance(a, b)`",
        cost_add | cost_mul => "an operator `+ - * /`",
        selector => "a kind, a class or `{names}`",
        placeholders | params => "`(`",
        param => "a parameter `name: kind`",
        param_type => "a kind",
        extern_pred => "`predicate`",
        extern_sampler | k_sampler => "`sampler`",
        extern_planner | k_planner => "`planner`",
        k_in => "`in`",
        k_goal | task_goal => "`goal`",
        sexpr => "a PDDL formula `(…)`",
        k_until => "`until`",
        k_to => "`to`",
        via | k_via => "`via`",
        budget | k_budget => "`budget`",
        count | k_count => "`count`",
        k_onto => "`onto`",
        auto_start | k_start => "`start`",
        auto_accept | k_accept => "`accept`",
        auto_state | k_state => "`state`",
        transition => "`->`",
        k_when => "`when`",
        k_any | any => "`any`",
        k_free => "`free`",
        k_and => "`and`",
        k_or => "`or`",
        cmp_op => "a comparison (`<`, `<=`, `>`, `>=`)",
        EOI => "the end of the item",
        _ => return None,
    })
}

/// The length of the name at the start of `s` (the grammar's `ident_raw`), 0 when `s` does
/// not start with one.
fn ident_len(s: &str) -> usize {
    let b = s.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    if b.first()
        .is_none_or(|c| !(c.is_ascii_alphabetic() || *c == b'_'))
    {
        return 0;
    }
    let mut i = 1;
    while i < b.len() && (word(b[i]) || b[i] == b'-' && b.get(i + 1).is_some_and(|c| word(*c))) {
        i += 1;
    }
    i
}

/// What `f` makes of the children of `p`, in a vector allocated once, for as many as `p`
/// has children. A tree holds many short lists (most calls have one or two arguments, most
/// paths one name), and a vector grown by pushes starts with room for four.
fn of<T>(p: P, mut f: impl FnMut(P) -> Option<T>) -> Vec<T> {
    let inner = p.into_inner();
    let mut out = Vec::with_capacity(inner.len());
    out.extend(inner.filter_map(&mut f));
    out
}

/// Turns pairs into syntax nodes. The grammar guarantees the shape of every pair, but the
/// conversion still checks and skips instead of unwrapping, so that a grammar change can only
/// lose a node, never panic.
struct Conv<'d> {
    file: FileId,
    /// The whole file's text (a `plan`'s goal is read from it by the PDDL reader).
    text: &'d str,
    /// Where the parsed text starts in the file.
    base: usize,
    diags: &'d mut Diags,
}

impl Conv<'_> {
    fn span(&self, p: &P) -> Span {
        let s = p.as_span();
        Span::new(self.file, self.base + s.start(), self.base + s.end())
    }

    fn ident(&self, p: P) -> Ident {
        Ident {
            text: Name::new(p.as_str()),
            span: self.span(&p),
        }
    }

    /// Reports "`what` is given twice" at `span`, pointing at `first`; once the list of
    /// diagnostics is full the error is only counted, and `what` is never worded (a block
    /// may repeat thousands of names).
    fn duplicate(&mut self, what: impl std::fmt::Display, span: Span, first: Span) {
        duplicate(self.diags, what, span, first);
    }

    fn string(&self, p: P) -> StrLit {
        let raw = p.as_str();
        let inner = raw
            .strip_prefix('"')
            .and_then(|r| r.strip_suffix('"'))
            .unwrap_or(raw);
        let mut value = String::with_capacity(inner.len());
        let mut chars = inner.chars();
        while let Some(c) = chars.next() {
            if c == '\\' {
                match chars.next() {
                    Some('n') => value.push('\n'),
                    Some('t') => value.push('\t'),
                    Some(o) => value.push(o),
                    None => {}
                }
            } else {
                value.push(c);
            }
        }
        StrLit {
            value,
            span: self.span(&p),
        }
    }

    fn number(&mut self, p: P) -> Number {
        let span = self.span(&p);
        // The grammar's number ends in digits or in a unit's letters (an exponent's `e` is
        // always followed by digits).
        let text = p.as_str();
        let digits = text.trim_end_matches(|c: char| c.is_ascii_alphabetic());
        let unit = Unit::of(&text[digits.len()..]);
        let mut value = digits.parse::<f64>().unwrap_or(f64::INFINITY);
        if !value.is_finite() {
            self.diags.push(Diagnostic::error(
                codes::BAD_NUMBER,
                "this number is too large",
                span,
            ));
            value = 0.0;
        }
        Number { value, unit, span }
    }

    fn numbers(&mut self, p: P) -> Numbers {
        let span = self.span(&p);
        let items = of(p, |c| (c.as_rule() == Rule::number).then(|| self.number(c)));
        Numbers { items, span }
    }

    fn range(&mut self, p: P) -> Range {
        let span = self.span(&p);
        let mut ns = p
            .into_inner()
            .filter(|c| c.as_rule() == Rule::number)
            .map(|c| self.number(c));
        let zero = Number {
            value: 0.0,
            unit: None,
            span,
        };
        let lo = ns.next().unwrap_or(zero);
        let hi = ns.next().unwrap_or(zero);
        Range { lo, hi, span }
    }

    fn path(&self, p: P) -> Path {
        let span = self.span(&p);
        Path::new(
            of(p, |c| (c.as_rule() == Rule::ident).then(|| self.ident(c))),
            span,
        )
    }

    fn shape(&mut self, p: P) -> Shape {
        let span = self.span(&p);
        let mut kind = ShapeKind::Box;
        let mut kind_span = span;
        let inner = p.into_inner();
        // Every child but the kind is an argument.
        let mut args = Vec::with_capacity(inner.len().saturating_sub(1));
        for c in inner {
            match c.as_rule() {
                Rule::shape_kind => {
                    kind_span = self.span(&c);
                    kind = match c.as_str() {
                        "cylinder" => ShapeKind::Cylinder,
                        "sphere" => ShapeKind::Sphere,
                        "capsule" => ShapeKind::Capsule,
                        _ => ShapeKind::Box,
                    };
                }
                Rule::arg => args.push(self.arg(c)),
                _ => {}
            }
        }
        Shape {
            kind,
            kind_span,
            args,
            span,
        }
    }

    fn value(&mut self, p: P) -> Value {
        let span = self.span(&p);
        self.value_parts(&mut p.into_inner().peekable(), span)
    }

    /// The value whose parts come next among `parts` (the grammar's `value_form`): its first
    /// part tells the form, and a number followed by a number is a range, a name followed by
    /// names a path. `span` stands in for a value with no parts.
    fn value_parts<'i>(
        &mut self,
        parts: &mut std::iter::Peekable<impl Iterator<Item = P<'i>>>,
        span: Span,
    ) -> Value {
        let Some(c) = parts.next() else {
            return Value::Free(span);
        };
        match c.as_rule() {
            Rule::k_free => Value::Free(self.span(&c)),
            Rule::number => {
                let lo = self.number(c);
                match parts.next_if(|h| h.as_rule() == Rule::number) {
                    // `lo..hi`: the grammar's only value of two numbers.
                    Some(h) => {
                        let hi = self.number(h);
                        Value::Range(Box::new(Range {
                            span: Span {
                                end: hi.span.end,
                                ..lo.span
                            },
                            lo,
                            hi,
                        }))
                    }
                    None => Value::Number(lo),
                }
            }
            Rule::vector => Value::Vector(self.numbers(c)),
            Rule::list => Value::List(self.numbers(c)),
            Rule::shape => Value::Shape(Box::new(self.shape(c))),
            Rule::any => {
                let span = self.span(&c);
                let mut kind = None;
                let mut filter = None;
                for x in c.into_inner() {
                    match x.as_rule() {
                        Rule::ident => kind = Some(self.ident(x)),
                        Rule::cond => filter = Some(self.cond(x)),
                        _ => {}
                    }
                }
                let kind = kind.unwrap_or(unnamed(span));
                Value::Any(Box::new(AnyOf { kind, filter }), span)
            }
            Rule::string => Value::String(self.string(c)),
            Rule::ident => Value::Path(self.names(c, parts).0),
            _ => Value::Free(span),
        }
    }

    /// The path of `head`, a name, and the names that follow it among `parts`, and where
    /// the last of them ends in the parsed text.
    fn names<'i>(
        &self,
        head: P<'i>,
        parts: &mut std::iter::Peekable<impl Iterator<Item = P<'i>>>,
    ) -> (Path, usize) {
        let mut end = head.as_span().end();
        let head = self.ident(head);
        if parts.peek().is_none_or(|x| x.as_rule() != Rule::ident) {
            return (Path::name(head), end);
        }
        let at = head.span;
        let mut names = vec![head];
        while let Some(next) = parts.next_if(|x| x.as_rule() == Rule::ident) {
            end = next.as_span().end();
            names.push(self.ident(next));
        }
        (Path::new(names, at), end)
    }

    fn arg(&mut self, p: P) -> Arg {
        if p.as_rule() == Rule::name_arg {
            return Arg {
                name: None,
                value: Value::Path(Path::name(self.ident(p))),
            };
        }
        let span = self.span(&p);
        let mut parts = p.into_inner().peekable();
        let first = self.value_parts(&mut parts, span);
        let Some(second) = parts.find(|c| c.as_rule() == Rule::named) else {
            return Arg {
                name: None,
                value: first,
            };
        };
        // `name: value`: the grammar read the name as a value.
        let name_span = first.span();
        let name = match first {
            Value::Path(path) => path.into_name().ok(),
            // The word `free` reads as the value of that name.
            Value::Free(s) => Some(Ident {
                text: "free".into(),
                span: s,
            }),
            _ => None,
        };
        if name.is_none() {
            self.diags.push(
                Diagnostic::error(
                    codes::SYNTAX,
                    "expected an argument's name before `:`",
                    name_span,
                )
                .with_hint("a named argument is written `name: value`"),
            );
        }
        let value_span = self.span(&second);
        Arg {
            name: name.map(Box::new),
            value: self.value_parts(&mut second.into_inner().peekable(), value_span),
        }
    }

    /// The arguments of `p`, a call whose argument list `( … )` ends it and starts after
    /// its name (which ends at `name_end`, a position in the parsed text), and the span of
    /// that list.
    fn args(&mut self, p: P, name_end: usize) -> (Vec<Arg>, Span) {
        let end = p.as_span().end();
        let open = open_paren(p.get_input(), name_end.min(end));
        let span = Span::new(self.file, self.base + open, self.base + end);
        // The arguments are the last children: room for those after the name.
        let inner = p.into_inner();
        let is_arg = |c: &P| matches!(c.as_rule(), Rule::arg | Rule::name_arg);
        let leading = inner.clone().take_while(|c| !is_arg(c)).count();
        let mut args = Vec::with_capacity(inner.len() - leading);
        args.extend(inner.filter(is_arg).map(|c| self.arg(c)));
        (args, span)
    }

    fn fields(&mut self, p: P) -> Vec<Field> {
        let inner = p.into_inner();
        let mut out: Vec<Field> = Vec::with_capacity(inner.len());
        // Where each name was first given, by name: a block may hold thousands of fields.
        let mut seen: FastMap<&str, Span> = FastMap::default();
        for f in inner.filter(|c| c.as_rule() == Rule::field) {
            let Some((text, field)) = self.field(f) else {
                continue;
            };
            if let Some(first) = seen.get(text) {
                duplicate_field(self.diags, text, field.name.span, *first);
                continue;
            }
            seen.insert(text, field.name.span);
            out.push(field);
        }
        out
    }

    /// One `name: value` of a block, and its name's text in the parsed input. The block
    /// drops a field whose name an earlier one has.
    fn field<'i>(&mut self, f: P<'i>) -> Option<(&'i str, Field)> {
        let span = self.span(&f);
        let mut name = None;
        let mut value = Value::Free(span);
        for c in f.into_inner() {
            match c.as_rule() {
                Rule::ident => name = Some((c.as_str(), self.ident(c))),
                Rule::value => value = self.value(c),
                _ => {}
            }
        }
        let (text, name) = name?;
        Some((text, Field { name, value, span }))
    }

    fn rotation(&mut self, p: P) -> (Rotation, Span) {
        let span = self.span(&p);
        let mut kind = "yaw";
        let mut rot = None;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::k_rpy => kind = "rpy",
                Rule::k_quat => kind = "quat",
                Rule::number => rot = Some(Rotation::Yaw(self.number(c))),
                Rule::vector => {
                    let v = self.numbers(c);
                    rot = Some(if kind == "quat" {
                        Rotation::Quat(v)
                    } else {
                        Rotation::Rpy(v)
                    });
                }
                _ => {}
            }
        }
        let rot = rot.unwrap_or(Rotation::Yaw(Number {
            value: 0.0,
            unit: None,
            span,
        }));
        (rot, span)
    }

    fn at(&mut self, p: P) -> At {
        let mut at = no_at(self.span(&p));
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::vector => at.position = self.numbers(c),
                Rule::rotation => at.rotation = Some(self.rotation(c)),
                _ => {}
            }
        }
        at
    }

    fn idents(&self, p: P) -> Vec<Ident> {
        of(p, |c| (c.as_rule() == Rule::ident).then(|| self.ident(c)))
    }

    fn params(&mut self, p: P) -> Vec<Param> {
        let inner = p.into_inner();
        let mut out = Vec::with_capacity(inner.len());
        for q in inner.filter(|c| c.as_rule() == Rule::param) {
            let span = self.span(&q);
            let mut name = None;
            let mut types = Vec::new();
            for c in q.into_inner() {
                match c.as_rule() {
                    Rule::ident => name = Some(self.ident(c)),
                    Rule::param_type => types = self.idents(c),
                    _ => {}
                }
            }
            if let Some(name) = name {
                out.push(Param { name, types, span });
            }
        }
        out
    }

    /// The name and parameters of a definition; every other child of `p` goes to `rest`.
    fn signature<'i>(
        &mut self,
        p: P<'i>,
        mut rest: impl FnMut(&mut Self, P<'i>),
    ) -> (Option<Ident>, Vec<Param>) {
        let mut name = None;
        let mut params = Vec::new();
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::ident => name = Some(self.ident(c)),
                Rule::params => params = self.params(c),
                _ => rest(self, c),
            }
        }
        (name, params)
    }

    // ----- items -----

    fn item(&mut self, p: P) -> Option<Item> {
        let span = self.span(&p);
        let kind = match p.as_rule() {
            Rule::import => {
                let s = child(p, Rule::string)?;
                ItemKind::Import(self.string(s))
            }
            Rule::robot => ItemKind::Robot(self.robot(p)?),
            Rule::world => ItemKind::World(self.world(p)?),
            Rule::domain => ItemKind::Domain(self.domain(p)?),
            Rule::bind => ItemKind::Bind(self.bind(p)?),
            Rule::predicate => {
                let mut body = None;
                let (name, params) = self.signature(p, |conv, c| {
                    if c.as_rule() == Rule::cond {
                        body = Some(conv.cond(c));
                    }
                });
                ItemKind::Predicate(PredicateDef {
                    name: name?,
                    params,
                    body: body?,
                })
            }
            Rule::fact => {
                let (name, params) = self.signature(p, |_, _| {});
                ItemKind::Fact(FactDef {
                    name: name?,
                    params,
                })
            }
            Rule::extern_decl => {
                let inner = p.into_inner().find(|c| {
                    matches!(
                        c.as_rule(),
                        Rule::extern_pred | Rule::extern_sampler | Rule::extern_planner
                    )
                })?;
                let kind = match inner.as_rule() {
                    Rule::extern_pred => ExternKind::Predicate,
                    Rule::extern_sampler => ExternKind::Sampler,
                    _ => ExternKind::Planner,
                };
                let (name, params) = self.signature(inner, |_, _| {});
                ItemKind::Extern(ExternDef {
                    kind,
                    name: name?,
                    params,
                })
            }
            Rule::action => {
                let mut body = None;
                let (name, params) = self.signature(p, |conv, c| {
                    if is_expr(c.as_rule()) {
                        body = Some(conv.expr(c));
                    }
                });
                ItemKind::Action(ActionDef {
                    name: name?,
                    params,
                    body: body?,
                })
            }
            Rule::task => {
                let (mut name, mut world, mut body, mut goal) = (None, None, None, None);
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::ident if name.is_none() => name = Some(self.ident(c)),
                        Rule::ident => world = Some(self.ident(c)),
                        Rule::task_goal => {
                            goal = child(c, Rule::cond).map(|x| Box::new(self.cond(x)))
                        }
                        r if is_expr(r) => body = Some(self.expr(c)),
                        _ => {}
                    }
                }
                ItemKind::Task(TaskDef {
                    name: name?,
                    world: world?,
                    body: body?,
                    goal,
                })
            }
            _ => return None,
        };
        Some(Item { kind, span })
    }

    fn robot(&mut self, p: P) -> Option<Robot> {
        let mut name = None;
        let mut urdf = None;
        let mut srdf = None;
        let mut parts = Vec::new();
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::ident => name = Some(self.ident(c)),
                Rule::urdf_src => {
                    for x in c.into_inner() {
                        match x.as_rule() {
                            Rule::string => urdf = Some(self.string(x)),
                            Rule::srdf_src => srdf = child(x, Rule::string).map(|y| self.string(y)),
                            _ => {}
                        }
                    }
                }
                Rule::robot_body => {
                    let inner = c.into_inner();
                    parts.reserve_exact(inner.len());
                    for part in inner {
                        if let Some(x) = self.robot_part(part) {
                            parts.push(x);
                        }
                    }
                }
                _ => {}
            }
        }
        Some(Robot {
            name: name?,
            urdf,
            srdf,
            parts,
        })
    }

    fn robot_part(&mut self, p: P) -> Option<RobotPart> {
        let span = self.span(&p);
        Some(match p.as_rule() {
            Rule::base => {
                let f = child(p, Rule::fields)?;
                RobotPart::Base(self.fields(f), span)
            }
            Rule::chain => {
                let mut ids = Vec::new();
                let mut at = None;
                let mut joints = Vec::new();
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::ident => ids.push(self.ident(c)),
                        Rule::at => at = Some(self.at(c)),
                        Rule::joint => {
                            if let Some(j) = self.joint(c) {
                                joints.push(j)
                            }
                        }
                        _ => {}
                    }
                }
                let mut ids = ids.into_iter();
                RobotPart::Chain(Chain {
                    name: ids.next()?,
                    from: ids.next()?,
                    at,
                    joints,
                    span,
                })
            }
            Rule::hand => {
                let mut ids = Vec::new();
                let mut open: Option<Number> = None;
                let mut closed: Option<Number> = None;
                let mut tcp: Option<At> = None;
                let mut fingers: Option<(Vec<Ident>, Span)> = None;
                for c in p.into_inner() {
                    let cspan = self.span(&c);
                    match c.as_rule() {
                        Rule::ident => ids.push(self.ident(c)),
                        Rule::hand_open | Rule::hand_closed => {
                            let is_open = c.as_rule() == Rule::hand_open;
                            let n = child(c, Rule::number).map(|x| self.number(x));
                            let slot = if is_open { &mut open } else { &mut closed };
                            if let Some(first) = slot {
                                let first = first.span;
                                let what = if is_open { "`open`" } else { "`closed`" };
                                self.duplicate(what, cspan, first);
                            } else {
                                *slot = n;
                            }
                        }
                        Rule::tcp => {
                            if let Some(first) = &tcp {
                                let first = first.span;
                                self.duplicate("`tcp`", cspan, first);
                                continue;
                            }
                            tcp = Some(self.at(c));
                        }
                        Rule::fingers => {
                            if let Some((_, first)) = &fingers {
                                let first = *first;
                                self.duplicate("`fingers`", cspan, first);
                                continue;
                            }
                            let names = child(c, Rule::names).map(|n| self.idents(n));
                            fingers = Some((names.unwrap_or_default(), cspan));
                        }
                        _ => {}
                    }
                }
                let mut ids = ids.into_iter();
                RobotPart::Hand(HandDef {
                    name: ids.next()?,
                    on: ids.next()?,
                    open,
                    closed,
                    tcp,
                    fingers,
                    span,
                })
            }
            Rule::collision => {
                let mut kind = CollisionKind::Hulls;
                let mut spheres = None;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::collision_kind => {
                            kind = match c.as_str() {
                                "spheres" => CollisionKind::Spheres,
                                "both" => CollisionKind::Both,
                                "decomposed" => CollisionKind::Decomposed,
                                _ => CollisionKind::Hulls,
                            }
                        }
                        Rule::string => spheres = Some(self.string(c)),
                        _ => {}
                    }
                }
                RobotPart::Collision(CollisionDef {
                    kind,
                    spheres,
                    span,
                })
            }
            Rule::group => {
                let mut name = None;
                let mut members = Vec::new();
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::ident => name = Some(self.ident(c)),
                        Rule::names => members = self.idents(c),
                        _ => {}
                    }
                }
                RobotPart::Group(name?, members, span)
            }
            Rule::config => {
                let mut ids = Vec::new();
                let mut values = None;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::ident => ids.push(self.ident(c)),
                        Rule::list => values = Some(self.numbers(c)),
                        _ => {}
                    }
                }
                let mut ids = ids.into_iter();
                RobotPart::Config(ConfigDef {
                    name: ids.next()?,
                    group: ids.next()?,
                    values: values?,
                    span,
                })
            }
            _ => return None,
        })
    }

    fn joint(&mut self, p: P) -> Option<JointDef> {
        let span = self.span(&p);
        let mut name = None;
        let mut kind = JointKind::Revolute;
        let mut kind_span = span;
        let mut axis: Option<AxisDef> = None;
        let mut axis_span = span;
        let mut limit: Option<Range> = None;
        let mut link: Option<(Shape, Option<At>)> = None;
        let mut link_span = span;
        let mut at: Option<At> = None;
        for c in p.into_inner() {
            let cspan = self.span(&c);
            match c.as_rule() {
                Rule::ident => name = Some(self.ident(c)),
                Rule::joint_kind => {
                    kind_span = cspan;
                    kind = match c.as_str() {
                        "prismatic" => JointKind::Prismatic,
                        "fixed" => JointKind::Fixed,
                        _ => JointKind::Revolute,
                    };
                }
                Rule::axis => {
                    if axis.is_some() {
                        self.duplicate("`axis`", cspan, axis_span);
                        continue;
                    }
                    axis_span = cspan;
                    for x in c.into_inner() {
                        match x.as_rule() {
                            Rule::axis_name => {
                                let s = x.as_str();
                                let negative = s.starts_with('-');
                                let axis_char = s.trim_start_matches('-');
                                axis = Some(AxisDef::Named {
                                    axis: match axis_char {
                                        "x" => 0,
                                        "y" => 1,
                                        _ => 2,
                                    },
                                    negative,
                                    span: self.span(&x),
                                });
                            }
                            Rule::vector => axis = Some(AxisDef::Vector(self.numbers(x))),
                            _ => {}
                        }
                    }
                }
                Rule::limit => {
                    if let Some(first) = &limit {
                        let first = first.span;
                        self.duplicate("`limit`", cspan, first);
                        continue;
                    }
                    limit = child(c, Rule::range).map(|x| self.range(x));
                }
                Rule::link => {
                    if link.is_some() {
                        self.duplicate("`link`", cspan, link_span);
                        continue;
                    }
                    link_span = cspan;
                    let mut shape = None;
                    let mut lat = None;
                    for x in c.into_inner() {
                        match x.as_rule() {
                            Rule::shape => shape = Some(self.shape(x)),
                            Rule::at => lat = Some(self.at(x)),
                            _ => {}
                        }
                    }
                    link = shape.map(|s| (s, lat));
                }
                Rule::at => {
                    if let Some(first) = &at {
                        let first = first.span;
                        self.duplicate("`at`", cspan, first);
                        continue;
                    }
                    at = Some(self.at(c));
                }
                _ => {}
            }
        }
        Some(JointDef {
            name: name?,
            kind,
            kind_span,
            axis,
            limit,
            link,
            at,
            span,
        })
    }

    /// A robot's placement, an entity of a world, or `floor none`.
    fn world_part(&mut self, x: P) -> Option<WorldPart> {
        let xspan = self.span(&x);
        match x.as_rule() {
            Rule::robot_at => {
                let mut id = None;
                let mut config = None;
                let mut at = None;
                for y in x.into_inner() {
                    match y.as_rule() {
                        Rule::ident if id.is_none() => id = Some(self.ident(y)),
                        Rule::ident => config = Some(self.ident(y)),
                        Rule::at => at = Some(self.at(y)),
                        _ => {}
                    }
                }
                Some(WorldPart::Robot(id?, at, config, xspan))
            }
            Rule::entity => self.entity(x).map(WorldPart::Entity),
            Rule::no_floor => Some(WorldPart::NoFloor(xspan)),
            _ => None,
        }
    }

    fn world(&mut self, p: P) -> Option<World> {
        let mut name = None;
        let mut kind = None;
        for c in p.into_inner() {
            let cspan = self.span(&c);
            match c.as_rule() {
                Rule::ident => name = Some(self.ident(c)),
                Rule::gate_world => {
                    let f = child(c, Rule::fields);
                    let fields = f.map(|f| self.fields(f)).unwrap_or_default();
                    kind = Some(WorldKind::Gates(fields, cspan));
                }
                Rule::world_body => {
                    kind = Some(WorldKind::Scene(of(c, |x| self.world_part(x))));
                }
                _ => {}
            }
        }
        Some(World {
            name: name?,
            kind: kind?,
        })
    }

    fn entity(&mut self, p: P) -> Option<EntityDef> {
        let span = self.span(&p);
        let mut kind = EntityKind::Object;
        let mut name = None;
        let mut shape = None;
        let mut placement = None;
        let mut class = None;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::entity_kind => {
                    kind = EntityKind::of(c.as_str()).unwrap_or(EntityKind::Object)
                }
                Rule::ident => name = Some(self.ident(c)),
                Rule::shape => shape = Some(self.shape(c)),
                Rule::at => placement = Some(Placement::At(self.at(c))),
                Rule::on_surface => {
                    let mut s = None;
                    let mut at = None;
                    for x in c.into_inner() {
                        match x.as_rule() {
                            Rule::ident => s = Some(self.ident(x)),
                            Rule::at => at = Some(self.at(x)),
                            _ => {}
                        }
                    }
                    if let (Some(s), Some(at)) = (s, at) {
                        placement = Some(Placement::On(s, at));
                    }
                }
                Rule::class_tag => class = child(c, Rule::ident).map(|x| self.ident(x)),
                _ => {}
            }
        }
        Some(EntityDef {
            kind,
            name: name?,
            shape: shape?,
            placement: placement?,
            class,
            span,
        })
    }

    fn domain(&mut self, p: P) -> Option<Domain> {
        let mut name = None;
        let mut source = None;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::ident => name = Some(self.ident(c)),
                Rule::pddl_file => {
                    source = child(c, Rule::string).map(|x| DomainSource::File(self.string(x)))
                }
                Rule::pddl_block => {
                    source = child(c, Rule::pddl_text).map(|x| DomainSource::Inline(self.span(&x)))
                }
                _ => {}
            }
        }
        Some(Domain {
            name: name?,
            source: source?,
        })
    }

    fn bind(&mut self, p: P) -> Option<Bind> {
        let mut domain = None;
        let mut b = Bind {
            domain: unnamed(self.span(&p)),
            types: Vec::new(),
            predicates: Vec::new(),
            actions: Vec::new(),
        };
        let inner = p.into_inner();
        let count = |rule: Rule| inner.clone().filter(|c| c.as_rule() == rule).count();
        b.types.reserve_exact(count(Rule::bind_type));
        b.predicates.reserve_exact(count(Rule::bind_pred));
        b.actions.reserve_exact(count(Rule::bind_action));
        for c in inner {
            let span = self.span(&c);
            match c.as_rule() {
                Rule::ident => domain = Some(self.ident(c)),
                Rule::bind_type => {
                    let mut name = None;
                    let inner = c.into_inner();
                    let mut selectors = Vec::with_capacity(inner.len().saturating_sub(1));
                    for x in inner {
                        match x.as_rule() {
                            Rule::ident => name = Some(self.ident(x)),
                            Rule::selector => {
                                let xspan = self.span(&x);
                                let is_set = x.as_str().starts_with('{');
                                let ids = self.idents(x);
                                if is_set {
                                    selectors.push(Selector::Set(ids, xspan));
                                } else if let Some(id) = ids.into_iter().next() {
                                    selectors.push(Selector::Name(id));
                                }
                            }
                            _ => {}
                        }
                    }
                    if let Some(name) = name {
                        b.types.push(BindType {
                            pddl_type: name,
                            selectors,
                            span,
                        });
                    }
                }
                Rule::bind_pred | Rule::bind_action => {
                    let is_pred = c.as_rule() == Rule::bind_pred;
                    let mut name = None;
                    let mut params = Vec::new();
                    let mut params_span = span;
                    let mut cond = None;
                    let mut expr = None;
                    let mut cost = None;
                    for x in c.into_inner() {
                        match x.as_rule() {
                            Rule::ident => name = Some(self.ident(x)),
                            Rule::placeholders => {
                                params_span = self.span(&x);
                                params = self.idents(x);
                            }
                            Rule::cond => cond = Some(self.cond(x)),
                            Rule::bind_cost => {
                                cost = x
                                    .into_inner()
                                    .find(|y| y.as_rule() == Rule::cost_sum)
                                    .map(|y| self.cost_expr(y));
                            }
                            r if is_expr(r) => expr = Some(self.expr(x)),
                            _ => {}
                        }
                    }
                    let Some(name) = name else { continue };
                    if is_pred {
                        if let Some(body) = cond {
                            b.predicates.push(BindPredicate {
                                name,
                                params,
                                params_span,
                                body,
                                span,
                            });
                        }
                    } else if let Some(body) = expr {
                        b.actions.push(BindAction {
                            name,
                            params,
                            params_span,
                            body,
                            cost,
                            span,
                        });
                    }
                }
                _ => {}
            }
        }
        b.domain = domain?;
        Some(b)
    }

    /// A `cost_sum`, `cost_product` or one of their operands as a tree; operators of one
    /// level group to the left.
    fn cost_expr(&mut self, p: P) -> CostExpr {
        let span = self.span(&p);
        match p.as_rule() {
            Rule::cost_sum | Rule::cost_product => {
                let mut acc: Option<CostExpr> = None;
                let mut op = CostOp::Add;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::cost_add | Rule::cost_mul => {
                            op = match c.as_str() {
                                "+" => CostOp::Add,
                                "-" => CostOp::Sub,
                                "*" => CostOp::Mul,
                                _ => CostOp::Div,
                            };
                        }
                        _ => {
                            let rhs = self.cost_expr(c);
                            acc = Some(match acc {
                                None => rhs,
                                Some(lhs) => CostExpr::Binary {
                                    op,
                                    span: lhs.span().join(rhs.span()),
                                    lhs: Box::new(lhs),
                                    rhs: Box::new(rhs),
                                },
                            });
                        }
                    }
                }
                acc.unwrap_or(CostExpr::Number(Number {
                    value: 0.0,
                    unit: None,
                    span,
                }))
            }
            Rule::number => CostExpr::Number(self.number(p)),
            Rule::cost_call => {
                let mut name = None;
                let mut args = Vec::new();
                let mut args_span = span;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::ident => {
                            let id = self.ident(c);
                            args_span = Span {
                                start: id.span.end,
                                ..span
                            };
                            name = Some(id);
                        }
                        _ => args.push(self.cost_expr(c)),
                    }
                }
                match name {
                    Some(name) => CostExpr::Call {
                        name,
                        args,
                        args_span,
                        span,
                    },
                    None => CostExpr::Name(unnamed(span)),
                }
            }
            _ => match p.into_inner().find(|c| c.as_rule() == Rule::ident) {
                Some(id) => CostExpr::Name(self.ident(id)),
                None => CostExpr::Name(unnamed(span)),
            },
        }
    }

    // ----- actions -----

    fn block(&mut self, p: P) -> Vec<Expr> {
        of(p, |c| is_expr(c.as_rule()).then(|| self.expr(c)))
    }

    fn opts(&mut self, c: P, opts: &mut Opts) -> bool {
        let span = self.span(&c);
        match c.as_rule() {
            Rule::via => {
                if let Some(first) = &opts.via {
                    let first = first.span;
                    self.duplicate("`via`", span, first);
                } else {
                    opts.via = child(c, Rule::ident).map(|x| self.ident(x));
                }
            }
            Rule::budget | Rule::count => {
                let is_budget = c.as_rule() == Rule::budget;
                let n = child(c, Rule::number).map(|x| self.number(x));
                let slot = if is_budget {
                    &mut opts.budget
                } else {
                    &mut opts.count
                };
                if let Some(first) = slot {
                    let first = first.span;
                    let what = if is_budget { "`budget`" } else { "`count`" };
                    self.duplicate(what, span, first);
                } else {
                    *slot = n;
                }
            }
            _ => return false,
        }
        true
    }

    fn call(&mut self, p: P) -> Call {
        let span = self.span(&p);
        let mut name = unnamed(span);
        // The name is the start of the call's text (the grammar makes no pair for it).
        let text = p.as_str();
        let start = p.as_span().start();
        let name_end = start + ident_len(text);
        if name_end > start {
            name = Ident {
                text: Name::new(&text[..name_end - start]),
                span: Span::new(self.file, self.base + start, self.base + name_end),
            };
        }
        let (args, args_span) = self.args(p, name_end);
        Call {
            name,
            args,
            args_span,
            span,
        }
    }

    fn expr(&mut self, p: P) -> Expr {
        let span = self.span(&p);
        let rule = p.as_rule();
        let kind = match rule {
            Rule::sequence => ExprKind::Sequence(self.block(p)),
            Rule::parallel => ExprKind::Parallel(self.block(p)),
            Rule::checkpoint => ExprKind::Checkpoint(self.block(p)),
            Rule::repeat => {
                let mut cond = None;
                let inner = p.into_inner();
                let mut body = Vec::with_capacity(inner.len().saturating_sub(1));
                for c in inner {
                    match c.as_rule() {
                        Rule::cond => cond = Some(self.cond(c)),
                        r if is_expr(r) => body.push(self.expr(c)),
                        _ => {}
                    }
                }
                let cond = cond.unwrap_or(always(span));
                ExprKind::Repeat(Box::new(cond), body)
            }
            Rule::move_to | Rule::pose | Rule::poses | Rule::tsr => {
                let mut group = None;
                let mut opts = Opts::default();
                let mut target = None;
                let mut at = None;
                let mut frame = None;
                let mut sampler = None;
                let mut fields = Vec::new();
                for c in p.into_inner() {
                    let r = c.as_rule();
                    match r {
                        Rule::ident if group.is_none() => group = Some(self.ident(c)),
                        Rule::ident => target = Some(MoveTarget::Named(self.ident(c))),
                        Rule::list => target = Some(MoveTarget::Values(self.numbers(c))),
                        Rule::at => at = Some(self.at(c)),
                        Rule::path => frame = Some(self.path(c)),
                        Rule::call => sampler = Some(self.call(c)),
                        Rule::fields => fields = self.fields(c),
                        Rule::hold => {
                            opts.hold = c
                                .into_inner()
                                .filter(|x| x.as_rule() == Rule::ident)
                                .map(|x| self.ident(x))
                                .collect()
                        }
                        _ => {
                            self.opts(c, &mut opts);
                        }
                    }
                }
                let group = group.unwrap_or(unnamed(span));
                match rule {
                    Rule::move_to => ExprKind::Move(Box::new(MoveTo {
                        group,
                        target: target.unwrap_or(MoveTarget::Values(Numbers {
                            items: Vec::new(),
                            span,
                        })),
                        opts,
                    })),
                    Rule::pose => ExprKind::Pose(Box::new(PoseAt {
                        group,
                        at: at.unwrap_or(no_at(span)),
                        frame,
                        opts,
                    })),
                    Rule::poses => ExprKind::Poses(
                        group,
                        Box::new(sampler.unwrap_or(no_call(span))),
                        Box::new(opts),
                    ),
                    _ => ExprKind::Tsr(group, fields, Box::new(opts)),
                }
            }
            Rule::relative => {
                let mut retreat = false;
                let mut group = None;
                let mut axis = (2u8, false, span);
                let mut distance = None;
                let mut in_tool = false;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::k_retreat => retreat = true,
                        Rule::ident => group = Some(self.ident(c)),
                        Rule::axis_name => {
                            let s = c.as_str();
                            let a = match s.trim_start_matches('-') {
                                "x" => 0,
                                "y" => 1,
                                _ => 2,
                            };
                            axis = (a, s.starts_with('-'), self.span(&c));
                        }
                        Rule::number => distance = Some(self.number(c)),
                        Rule::k_tool => in_tool = true,
                        _ => {}
                    }
                }
                match distance {
                    Some(distance) => ExprKind::Relative(Box::new(RelativeMove {
                        retreat,
                        group: group.unwrap_or(unnamed(span)),
                        axis: axis.0,
                        negative: axis.1,
                        axis_span: axis.2,
                        distance,
                        in_tool,
                    })),
                    None => ExprKind::Sequence(Vec::new()),
                }
            }
            Rule::hand_move => {
                let mut hand = None;
                let mut setting = HandSetting::Open;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::ident => hand = Some(self.ident(c)),
                        Rule::hand_setting => {
                            if c.as_str() == "close" {
                                setting = HandSetting::Close;
                            }
                        }
                        _ => {}
                    }
                }
                ExprKind::Hand(hand, setting)
            }
            Rule::attach => {
                let mut obj = None;
                let mut hand = None;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::path => obj = Some(self.path(c)),
                        Rule::ident => hand = Some(self.ident(c)),
                        _ => {}
                    }
                }
                match (obj, hand) {
                    (Some(o), Some(h)) => ExprKind::Attach(o, h),
                    _ => ExprKind::Sequence(Vec::new()),
                }
            }
            Rule::detach => {
                let mut paths = Vec::new();
                for c in p.into_inner() {
                    if c.as_rule() == Rule::path {
                        paths.push(self.path(c));
                    }
                }
                let mut it = paths.into_iter();
                match it.next() {
                    Some(o) => ExprKind::Detach(o, it.next()),
                    None => ExprKind::Sequence(Vec::new()),
                }
            }
            Rule::set_fact => {
                let mut negated = false;
                let mut call = no_call(span);
                let mut first = None;
                let mut name_end = p.as_span().start();
                for c in p.clone().into_inner() {
                    match c.as_rule() {
                        Rule::k_not => negated = true,
                        Rule::ident => {
                            let id = self.ident(c.clone());
                            first = Some(id.span);
                            name_end = c.as_span().end();
                            call.name = id;
                            break;
                        }
                        _ => {}
                    }
                }
                (call.args, call.args_span) = self.args(p, name_end);
                if let Some(f) = first {
                    call.span = f.join(call.args_span);
                }
                ExprKind::Set(negated, Box::new(call))
            }
            Rule::plan => {
                let mut domain = None;
                let mut goal = span;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::ident => domain = Some(self.ident(c)),
                        Rule::sexpr => goal = self.span(&c),
                        _ => {}
                    }
                }
                let (gd, diags) = crate::pddl::parse_goal(goal.file, self.text, goal.range());
                ExprKind::Plan(
                    domain.unwrap_or(unnamed(span)),
                    std::sync::Arc::new(PlanGoal {
                        span: goal,
                        gd,
                        diags,
                    }),
                )
            }
            Rule::automaton => ExprKind::Automaton(self.automaton(p)),
            Rule::traverse => ExprKind::Traverse,
            _ => ExprKind::Call(self.call(p)),
        };
        Expr { kind, span }
    }

    fn automaton(&mut self, p: P) -> Automaton {
        let inner = p.into_inner();
        let mut a = Automaton {
            starts: Vec::new(),
            accepts: Vec::new(),
            states: Vec::with_capacity(inner.len()),
        };
        for c in inner {
            let span = self.span(&c);
            match c.as_rule() {
                Rule::auto_start => a.starts.extend(self.idents(c)),
                Rule::auto_accept => a.accepts.extend(self.idents(c)),
                Rule::auto_state => {
                    let mut name = None;
                    let inner = c.into_inner();
                    let mut branches = Vec::with_capacity(inner.len().saturating_sub(1));
                    for x in inner {
                        match x.as_rule() {
                            Rule::ident => name = Some(self.ident(x)),
                            Rule::branch => branches.push(self.branch(x)),
                            _ => {}
                        }
                    }
                    if let Some(name) = name {
                        a.states.push(StateDef {
                            name,
                            branches,
                            span,
                        });
                    }
                }
                _ => {}
            }
        }
        a
    }

    fn branch(&mut self, p: P) -> Branch {
        let span = self.span(&p);
        let mut action = None;
        let inner = p.into_inner();
        let mut transitions = Vec::with_capacity(inner.len().saturating_sub(1));
        for c in inner {
            match c.as_rule() {
                Rule::transition => transitions.extend(self.transition(c)),
                r if is_expr(r) => action = Some(self.expr(c)),
                _ => {}
            }
        }
        Branch {
            action: action.unwrap_or(Expr {
                kind: ExprKind::Sequence(Vec::new()),
                span,
            }),
            transitions,
        }
    }

    /// `-> TARGET [when GUARD]`.
    fn transition(&mut self, p: P) -> Option<Transition> {
        let span = self.span(&p);
        let mut target = None;
        let mut guard = None;
        for x in p.into_inner() {
            match x.as_rule() {
                Rule::ident => target = Some(self.ident(x)),
                Rule::cond => guard = Some(self.cond(x)),
                _ => {}
            }
        }
        Some(Transition {
            target: target?,
            guard,
            span,
        })
    }

    // ----- conditions -----

    fn pred_call(&mut self, p: P) -> PredCall {
        let span = self.span(&p);
        let mut parts = p.clone().into_inner().peekable();
        let (name, name_end) = match parts.next_if(|c| c.as_rule() == Rule::ident) {
            Some(head) => self.names(head, &mut parts),
            None => (Path::new(Vec::new(), span), p.as_span().start()),
        };
        let (args, args_span) = self.args(p, name_end);
        PredCall {
            name,
            args,
            args_span,
            span,
        }
    }

    fn cond(&mut self, p: P) -> Cond {
        let span = self.span(&p);
        let rule = p.as_rule();
        match rule {
            Rule::cond | Rule::cond_and => {
                // The operands alternate with the `and`s (or `or`s) between them: room for
                // exactly the operands, as a list grown by doubling would copy a long one
                // again and again.
                let inner = p.into_inner();
                let mut parts: Vec<Cond> = Vec::with_capacity(inner.len().div_ceil(2));
                parts.extend(
                    inner
                        .filter(|c| matches!(c.as_rule(), Rule::cond_and | Rule::cond_not))
                        .map(|c| self.cond(c)),
                );
                if parts.len() == 1 {
                    return parts.pop().expect("one element: checked by the length");
                }
                let kind = if rule == Rule::cond {
                    CondKind::Or(parts)
                } else {
                    CondKind::And(parts)
                };
                Cond { kind, span }
            }
            Rule::cond_not => {
                let mut negated = false;
                let mut inner = None;
                let mut call = None;
                let mut op = CmpOp::Lt;
                let mut n = None;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::k_not => negated = true,
                        Rule::k_true => inner = Some(always(span)),
                        Rule::k_false => {
                            inner = Some(Cond {
                                kind: CondKind::False,
                                span,
                            })
                        }
                        Rule::cond | Rule::cond_not => inner = Some(self.cond(c)),
                        Rule::quant => inner = Some(self.quant(c)),
                        // A predicate call, compared with a number when an operator
                        // follows.
                        Rule::pred_call => call = Some(self.pred_call(c)),
                        Rule::cmp_op => {
                            // The grammar admits only the four symbols.
                            op = CmpOp::by_symbol(c.as_str()).unwrap_or(CmpOp::Lt);
                        }
                        Rule::number => n = Some(self.number(c)),
                        _ => {}
                    }
                }
                // The spans come from the parts: the rule's own span takes in the spaces
                // after a call that no operator follows.
                match (call, n) {
                    (Some(call), Some(n)) => {
                        inner = Some(Cond {
                            span: Span {
                                end: n.span.end,
                                ..call.span
                            },
                            kind: CondKind::Compare(Box::new(call), op, n),
                        })
                    }
                    (Some(call), None) => {
                        inner = Some(Cond {
                            span: call.span,
                            kind: CondKind::Pred(call),
                        })
                    }
                    (None, _) => {}
                }
                let inner = inner.unwrap_or(always(span));
                if negated {
                    Cond {
                        span: Span {
                            end: inner.span.end.max(span.start),
                            ..span
                        },
                        kind: CondKind::Not(Box::new(inner)),
                    }
                } else {
                    inner
                }
            }
            _ => always(span),
        }
    }

    /// `forall x: KIND . COND` or `exists x: KIND . COND`.
    fn quant(&mut self, p: P) -> Cond {
        let span = self.span(&p);
        let mut all = true;
        let mut names = Vec::with_capacity(2);
        let mut body = None;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::k_exists => all = false,
                Rule::ident => names.push(self.ident(c)),
                Rule::cond => body = Some(self.cond(c)),
                _ => {}
            }
        }
        let mut names = names.into_iter();
        let var = names.next().unwrap_or(unnamed(span));
        let kind = names.next().unwrap_or(unnamed(span));
        let body = body.unwrap_or(always(span));
        Cond {
            span: Span {
                end: body.span.end.max(span.start),
                ..span
            },
            kind: CondKind::Quant(Box::new(Quant {
                all,
                var,
                kind,
                body,
            })),
        }
    }
}

/// The first child of `p` that `rule` made.
fn child(p: P, rule: Rule) -> Option<P> {
    p.into_inner().find(|c| c.as_rule() == rule)
}

/// The name that stands in at `span` where the text gives none.
fn unnamed(span: Span) -> Ident {
    Ident {
        text: Name::new(""),
        span,
    }
}

/// The call that stands in at `span` where the text gives none.
fn no_call(span: Span) -> Call {
    Call {
        name: unnamed(span),
        args: Vec::new(),
        args_span: span,
        span,
    }
}

/// The placement with no position and no rotation at `span`.
fn no_at(span: Span) -> At {
    At {
        position: Numbers {
            items: Vec::new(),
            span,
        },
        rotation: None,
        span,
    }
}

/// The condition that always holds, at `span`.
fn always(span: Span) -> Cond {
    Cond {
        kind: CondKind::True,
        span,
    }
}

/// Where a call's argument list starts: the `(` at or after `at` in `input`, past the
/// spaces and comments between a name and its list (the grammar's `WHITESPACE`).
fn open_paren(input: &str, mut at: usize) -> usize {
    while let Some(rest) = input.get(at..) {
        let skip = if rest.starts_with("//") {
            rest.find('\n').unwrap_or(rest.len())
        } else if let Some(body) = rest.strip_prefix("/*") {
            body.find("*/").map_or(rest.len(), |i| i + 4)
        } else {
            match rest.chars().next() {
                Some(c @ (' ' | '\t'..='\r' | '\u{feff}')) => c.len_utf8(),
                _ => return at,
            }
        };
        at += skip;
    }
    at
}

fn is_expr(r: Rule) -> bool {
    use Rule::*;
    matches!(
        r,
        sequence
            | parallel
            | repeat
            | checkpoint
            | move_to
            | poses
            | pose
            | tsr
            | hand_move
            | relative
            | attach
            | detach
            | set_fact
            | plan
            | automaton
            | traverse
            | call
    )
}

/// Reports `what` at `span` as given twice, first at `first`.
fn duplicate(diags: &mut Diags, what: impl std::fmt::Display, span: Span, first: Span) {
    if diags.is_full() {
        diags.count_dropped_error();
        return;
    }
    diags.push(
        Diagnostic::error(
            codes::DUPLICATE_PART,
            format!("{what} is given twice"),
            span,
        )
        .with_label(first, "first given here"),
    );
}

fn duplicate_field(diags: &mut Diags, name: &str, span: Span, first: Span) {
    duplicate(diags, format_args!("the field `{name}`"), span, first);
}
