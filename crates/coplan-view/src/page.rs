//! The HTML page: the data as JSON in a `<script type="application/json">`,
//! the committed viewer bundle (`assets/viewer.js`, three.js inside) inline,
//! so the file opens from disk with no server and no network.

use crate::data::ViewData;

/// The viewer bundle, built by `js/build.sh` (docs/view.md).
pub const VIEWER_JS: &str = include_str!("../assets/viewer.js");

/// The id of the data element.
pub const DATA_ID: &str = "coplan-view-data";

const STYLE: &str = "\
html,body{margin:0;height:100%;background:#f4f5f7;color:#222;font:13px system-ui,sans-serif}\
#app{display:flex;flex-direction:column;height:100%}\
#scene{flex:1;min-height:200px;position:relative}\
#scene canvas{display:block}\
#hud{position:absolute;left:8px;top:6px;pointer-events:none;line-height:1.4;text-shadow:0 0 3px #fff}\
#controls{display:flex;gap:8px;align-items:center;padding:4px 8px;background:#e6e8ec}\
#controls input[type=range]{flex:1}\
#plot{height:90px;width:100%;display:block;background:#fff;border-top:1px solid #ccc}";

/// The complete page of `data`.
pub fn html(data: &ViewData) -> Result<String, serde_json::Error> {
    let json = serde_json::to_string(data)?;
    let title = escape_html(&format!("{} — coplan view", data.task));
    // `<` never appears raw inside the script elements: a `</script>` in a
    // name or in the bundle must not end them.
    let json = json.replace('<', "\\u003c");
    let js = VIEWER_JS.replace("</script", "<\\/script");
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width,initial-scale=1\">\n\
         <title>{title}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n\
         <div id=\"app\"><div id=\"scene\"><div id=\"hud\"></div></div>\
         <div id=\"controls\"></div><canvas id=\"plot\"></canvas></div>\n\
         <script type=\"application/json\" id=\"{DATA_ID}\">{json}</script>\n\
         <script>{js}</script>\n</body>\n</html>\n"
    ))
}

/// The data a page holds, read back (for tests and tools).
pub fn embedded_data(page: &str) -> Option<serde_json::Value> {
    let open = format!("<script type=\"application/json\" id=\"{DATA_ID}\">");
    let start = page.find(&open)? + open.len();
    let end = start + page[start..].find("</script>")?;
    serde_json::from_str(&page[start..end]).ok()
}

fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
