//! parse -> print -> parse. Never panics; when the input has no errors the
//! print reparses without errors to the same tree and is a fixpoint.
//! Every crash found becomes a file in `../regressions/`, which the
//! `roundtrip::fuzz_regressions` test replays.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pddl_parse::visit::eq_ignoring_layout;
use pddl_parse::{parse_domain, parse_file, parse_problem, print_domain, print_problem};
use pddl_parse::{FileId, PddlFile};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let parse = parse_file(text, FileId(0));
    let clean = !parse.has_errors();
    match parse.tree {
        Some(PddlFile::Domain(domain)) => {
            let printed = print_domain(&domain);
            let reparse = parse_domain(&printed, FileId(0));
            if clean {
                assert!(!reparse.has_errors(), "errors after printing:\n{printed}");
                assert!(eq_ignoring_layout(&reparse.tree, &domain), "reparse differs:\n{printed}");
                assert_eq!(print_domain(&reparse.tree), printed, "not a fixpoint");
            }
        }
        Some(PddlFile::Problem(problem)) => {
            let printed = print_problem(&problem);
            let reparse = parse_problem(&printed, FileId(0));
            if clean {
                assert!(!reparse.has_errors(), "errors after printing:\n{printed}");
                assert!(eq_ignoring_layout(&reparse.tree, &problem), "reparse differs:\n{printed}");
                assert_eq!(print_problem(&reparse.tree), printed, "not a fixpoint");
            }
        }
        None => {}
    }
});
