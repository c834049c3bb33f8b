//! The presets' texts say what the model does at them.

use carausius_session::{Command, Session};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// fig3b's caption: mostly two legs swing at a time and for moments three, as the metrics show.
#[test]
fn fig3b_says_how_many_legs_swing_as_the_metrics_show_it() {
    let mut s = Session::new();
    s.apply(Command::ApplyPreset { id: "fig3b".into() });
    let caption = s.preset().unwrap().caption;
    assert!(caption.contains("mostly two") && caption.contains("three"));
    let (mut two, mut three, mut more) = (0, 0, 0);
    for _ in 0..5 {
        s.fast_forward(6.0);
        // What the page's metrics show: the most in swing at once.
        assert_eq!(s.metrics().unwrap().max_legs_in_swing, 3);
        for x in s.window_samples() {
            match x.legs.iter().filter(|l| l.state > 0).count() {
                2 => two += 1,
                3 => three += 1,
                n if n > 3 => more += 1,
                _ => {}
            }
        }
    }
    assert!(
        two > 2 * three && three > 0 && more == 0,
        "{two} {three} {more}"
    );
}

/// no-targeting's caption is about where the legs touch down: its footprints are on, and other
/// presets leave them as the preset says.
#[test]
fn no_targeting_shows_the_footprints_its_caption_is_about() {
    let mut s = Session::new();
    s.apply(Command::ApplyPreset {
        id: "no-targeting".into(),
    });
    assert!(
        s.preset()
            .unwrap()
            .caption
            .contains("touchdown points spread")
    );
    assert!(s.view().footprints);
    s.fast_forward(5.0);
    assert!(s.footprints().len() > 20);
    s.apply(Command::ApplyPreset { id: "fig3a".into() });
    assert!(!s.view().footprints);
}
