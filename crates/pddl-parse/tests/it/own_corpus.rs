//! Snapshots of every file in the repository's own `corpus/`: the tree
//! (spans cleared, so layout changes in a file do not churn it) and the
//! canonical print.

use pddl_parse::ast::PddlFile;
use pddl_parse::visit::clear_spans;
use pddl_parse::{parse_file, print_domain, print_problem, FileId};

#[test]
fn corpus_files_tree_and_canonical_print() {
    insta::glob!("../../../../corpus", "**/*.pddl", |path| {
        let text = std::fs::read_to_string(path).unwrap();
        let parse = parse_file(&text, FileId(0));
        assert!(
            !parse.has_errors(),
            "{}: {:?}",
            path.display(),
            parse.diagnostics
        );
        let (tree, printed) = match parse.tree.expect("a corpus file is a domain or a problem") {
            PddlFile::Domain(mut domain) => {
                let printed = print_domain(&domain);
                clear_spans(&mut domain);
                (format!("{domain:#?}"), printed)
            }
            PddlFile::Problem(mut problem) => {
                let printed = print_problem(&problem);
                clear_spans(&mut problem);
                (format!("{problem:#?}"), printed)
            }
        };
        insta::assert_snapshot!("print", printed);
        insta::assert_snapshot!("tree", tree);
    });
}
