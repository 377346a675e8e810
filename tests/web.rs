//! The browser build, in headless Chromium (wasm-bindgen-test; `cargo xtask test` runs it): the paper
//! preset reaches `arrived` with the native trajectory hash; drawing puts the expected pixels on a real
//! canvas; a pointer drag moves the obstacle under it.
#![cfg(target_arch = "wasm32")]

#[path = "common/pinned.rs"]
mod pinned;

use shoal::mission::{Outcome, Stepper, World};
use shoal::scenario::preset;
use shoal::web::Playground;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn every_preset_gives_the_native_hash_in_the_browser() {
    for (name, want) in pinned::PINNED {
        let mut w = World::new(preset(name).unwrap()).unwrap();
        Stepper::new().run_to_end(&mut w);
        assert_eq!(
            w.hash(),
            *want,
            "{name}: {:016x} in wasm, {want:016x} natively",
            w.hash()
        );
        if *name == "paper" {
            assert_eq!(w.outcome(), Outcome::Arrived);
            assert_eq!(w.collisions(), 0);
        }
    }
}

#[wasm_bindgen_test]
fn the_playground_handle_runs_the_same_run() {
    let mut pg = Playground::new("paper").unwrap();
    let hash = pg.run_to_end(100_000);
    assert_eq!(pg.phase(), "arrived");
    assert_eq!(hash, format!("{:016x}", pinned::PINNED[0].1));
}

fn canvas(w: u32, h: u32) -> (HtmlCanvasElement, CanvasRenderingContext2d) {
    let doc = web_sys::window().unwrap().document().unwrap();
    let c: HtmlCanvasElement = doc.create_element("canvas").unwrap().dyn_into().unwrap();
    c.set_width(w);
    c.set_height(h);
    doc.body().unwrap().append_child(&c).unwrap();
    let ctx: CanvasRenderingContext2d = c.get_context("2d").unwrap().unwrap().dyn_into().unwrap();
    (c, ctx)
}

fn pixel(ctx: &CanvasRenderingContext2d, x: f64, y: f64) -> [u8; 4] {
    let d = ctx
        .get_image_data(x.round(), y.round(), 1.0, 1.0)
        .unwrap()
        .data();
    [d[0], d[1], d[2], d[3]]
}

#[wasm_bindgen_test]
fn drawing_puts_obstacles_where_they_are_and_nothing_outside_the_world() {
    let (_c, ctx) = canvas(600, 400);
    let mut pg = Playground::new("paper").unwrap();
    pg.resize(600.0, 400.0);
    pg.draw(&ctx);
    // The obstacle colour (#a06a3c at alpha 230 over the sea #f3f8fc) at each obstacle's centre.
    for j in 0..2 {
        let c = pg.obstacle_center_px(j);
        let [r, g, b, a] = pixel(&ctx, c[0], c[1]);
        let want = |fg: f64, bg: f64| (fg * 230.0 + bg * 25.0) / 255.0;
        assert_eq!(a, 255);
        for (got, w) in [
            (r, want(160.0, 243.0)),
            (g, want(106.0, 248.0)),
            (b, want(60.0, 252.0)),
        ] {
            assert!(
                (got as f64 - w).abs() <= 3.0,
                "obstacle {j}: rgb ({r}, {g}, {b})"
            );
        }
    }
    // Outside the world rectangle the canvas keeps its plain background.
    let rect = pg.world_rect_px();
    for (x, y) in [
        (2.0, 2.0),
        (rect[0] - 4.0, 200.0),
        (rect[2] + 4.0, 200.0),
        (300.0, rect[3] + 4.0),
        (598.0, 398.0),
    ] {
        if x < 0.0 || y < 0.0 || x >= 600.0 || y >= 400.0 {
            continue;
        }
        assert_eq!(pixel(&ctx, x, y), [255, 255, 255, 255], "at ({x}, {y})");
    }
}

#[wasm_bindgen_test]
fn a_pointer_drag_moves_the_obstacle_under_it() {
    let mut pg = Playground::new("paper").unwrap();
    pg.resize(600.0, 400.0);
    let before = pg.obstacle_center(1);
    let at = pg.obstacle_center_px(1);
    assert_eq!(pg.pointer_down(at[0], at[1]), "obstacle 1 (rectangle)");
    for k in 1..=10 {
        pg.pointer_move(at[0] + 3.0 * k as f64, at[1] + 2.0 * k as f64)
            .unwrap();
    }
    pg.pointer_up();
    let after = pg.obstacle_center(1);
    // 30 px right and 20 px down on a view of the 100 m × 60 m world.
    let px_per_m = ((600.0 - 24.0) / 100.0f64).min((400.0 - 24.0) / 60.0);
    assert!(
        (after[0] - before[0] - 30.0 / px_per_m).abs() < 1e-9,
        "{before:?} → {after:?}"
    );
    assert!(
        (after[1] - before[1] + 20.0 / px_per_m).abs() < 1e-9,
        "{before:?} → {after:?}"
    );
    // A drag onto an AUV is refused and the obstacle stays.
    let mut pg = Playground::new("paper").unwrap();
    pg.resize(600.0, 400.0);
    let at = pg.obstacle_center_px(1);
    pg.pointer_down(at[0], at[1]);
    // The leader's start (14, 30) m, where the AUVs are: 12 + 14·5.76 px, 27.2 + (60 − 30)·5.76 px.
    let err = pg.pointer_move(12.0 + 14.0 * 5.76, 27.2 + 30.0 * 5.76);
    assert!(
        err.is_err(),
        "dropping the rectangle on the AUVs must be refused"
    );
    assert_eq!(pg.obstacle_center(1), before);
}
