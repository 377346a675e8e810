//! The docs say what is: lists in them that the code also holds are checked against the code.

/// The README lists every kind of reason a run can give, as `Reason::KINDS` names them.
#[test]
fn the_readme_lists_every_kind_of_reason() {
    let readme = include_str!("../README.md");
    let at = readme.find("The kinds: ").expect("a list of the kinds");
    let list = &readme[at..at + readme[at..].find("(`src/mission/reason/").unwrap()];
    for kind in shoal::mission::Reason::KINDS {
        assert!(
            list.contains(&format!("`{kind}`")),
            "{kind} is not in the README's list"
        );
    }
}
