//! The report's stylesheet: one column that fits any width, tables that
//! scroll inside their own box instead of widening the page, and a print
//! sheet with repeated table headers and unbroken rows and figures.

/// The whole stylesheet, inlined into `report.html`.
pub const STYLE: &str = r#"
*,*::before,*::after{box-sizing:border-box}
html{-webkit-text-size-adjust:100%;text-size-adjust:100%}
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;line-height:1.5;
 max-width:1100px;margin:0 auto;padding:1rem;color:#1d1d1d;background:#fff;overflow-wrap:break-word}
h1{font-size:1.6rem;line-height:1.25}h2{font-size:1.3rem;margin-top:2.2rem;border-bottom:1px solid #ddd}
h3{font-size:1.1rem;margin-top:1.6rem}
a{color:#0b5cab}
nav ol{columns:2 14rem;padding-left:1.2rem}
.scroll{overflow-x:auto;-webkit-overflow-scrolling:touch;max-width:100%;margin:1rem 0}
table{border-collapse:collapse;font-size:.92rem}
table.wide{min-width:56rem}
td.quote{min-width:16rem}
th,td{border:1px solid #ccc;padding:.3rem .5rem;text-align:left;vertical-align:top}
thead th{background:#f1f3f5}
td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
.nowrap{white-space:nowrap}
.pass{color:#17662c;font-weight:bold}.fail{color:#b00020;font-weight:bold}
.thin{background:#fff4d6}.flag{color:#8a5a00;font-weight:bold;white-space:nowrap}
li.error{color:#b00020}
li.warning{color:#8a5a00}
p.ok{color:#17662c}
figure{margin:1.2rem 0}
figure img{display:block;max-width:100%;height:auto;border:1px solid #ddd}
svg{display:block;max-width:100%;height:auto}
figcaption{color:#444;font-size:.92rem}
.pair{display:grid;grid-template-columns:1fr 1fr;gap:1rem}
.pair>div{min-width:0;border-left:4px solid #ddd;padding-left:.8rem}
.pair>div.paper{border-color:#e69f00}.pair>div.ours{border-color:#0072b2}
blockquote{margin:.4rem 0;font-style:italic}
code{background:#f1f3f5;padding:0 .2em;overflow-wrap:anywhere}
.note{color:#444;font-size:.92rem}
@media (max-width:700px){
 body{padding:.6rem}
 h1{font-size:1.3rem}
 .pair{grid-template-columns:1fr}
 table{font-size:.85rem}
}
@media print{
 @page{margin:15mm}
 body{max-width:none;padding:0;font-size:10pt}
 nav{display:none}
 .scroll{overflow:visible}
 thead{display:table-header-group}
 tr,figure,img,svg,.pair>div{break-inside:avoid;page-break-inside:avoid}
 h2,h3{break-after:avoid;page-break-after:avoid}
 a{color:inherit;text-decoration:none}
 table{font-size:8.5pt}
}
"#;
