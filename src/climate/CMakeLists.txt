# climate
