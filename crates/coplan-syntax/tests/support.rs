/// The AST as JSON with every span removed (shared by the integration tests).
#[allow(dead_code)]
pub fn ast_without_spans(text: &str) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(map) => {
                map.retain(|k, _| k != "span" && !k.ends_with("_span"));
                map.values_mut().for_each(strip);
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut v = serde_json::to_value(coplan_syntax::parse(text).ast).unwrap();
    strip(&mut v);
    v
}
