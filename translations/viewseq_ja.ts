<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="ja_JP" sourcelanguage="en">
<context>
    <name>MainWindow</name>
    <message>
        <source>Unsaved changes</source>
        <translation>未保存の変更</translation>
    </message>
    <message>
        <source>The project has unsaved changes. Save them?</source>
        <translation>プロジェクトに未保存の変更があります。保存しますか?</translation>
    </message>
    <message>
        <source>Save project</source>
        <translation>プロジェクトを保存</translation>
    </message>
    <message>
        <source>ViewSeq projects (*.vsproj)</source>
        <translation>ViewSeq プロジェクト (*.vsproj)</translation>
    </message>
    <message>
        <source>Recover project</source>
        <translation>プロジェクトの復元</translation>
    </message>
    <message>
        <source>ViewSeq Studio did not exit normally. Restore the autosaved project?</source>
        <translation>ViewSeq Studio は正常に終了しませんでした。自動保存されたプロジェクトを復元しますか?</translation>
    </message>
    <message>
        <source>Recovery failed</source>
        <translation>復元に失敗しました</translation>
    </message>
    <message>
        <source>Simulate acquisition</source>
        <translation>取得走行のシミュレーション</translation>
    </message>
    <message>
        <source>Build map</source>
        <translation>地図の構築</translation>
    </message>
    <message>
        <source>Open or simulate a dataset first.</source>
        <translation>先にデータセットを開くかシミュレーションしてください。</translation>
    </message>
    <message>
        <source>campus demo</source>
        <translation>キャンパスのデモ</translation>
    </message>
    <message>
        <source>Build map: %1 frames tracked, %2 points</source>
        <translation>地図を構築中: %1 フレーム追跡、%2 点</translation>
    </message>
    <message>
        <source>Layout reset</source>
        <translation>レイアウトを元に戻しました</translation>
    </message>
    <message>
        <source>&lt;table&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;S&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Select tool: click a route, vertex or location; drag a vertex or location&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+R&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Draw a new route: click adds a vertex&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Enter&lt;/b&gt;, double click&lt;/td&gt;&lt;td&gt;Finish the route&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Esc&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Cancel drawing&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Delete&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Delete the selected vertex, or the selected route&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+Z&lt;/b&gt;, &lt;b&gt;Ctrl+Y&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Undo, redo&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+G&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Snap to grid&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;F&lt;/b&gt;, &lt;b&gt;T&lt;/b&gt;, &lt;b&gt;3&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Fit all, top view, 3D view&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;+&lt;/b&gt;, &lt;b&gt;-&lt;/b&gt;, wheel&lt;/td&gt;&lt;td&gt;Zoom&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+M&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Build map&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+Shift+G&lt;/b&gt;, &lt;b&gt;Ctrl+Shift+E&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Generate views, evaluate the selected route&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+.&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Cancel the running job&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</source>
        <translation>&lt;table&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;S&lt;/b&gt;&lt;/td&gt;&lt;td&gt;選択ツール: 経路・頂点・地点をクリック、頂点や地点をドラッグ&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+R&lt;/b&gt;&lt;/td&gt;&lt;td&gt;新しい経路を描く: クリックで頂点を追加&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Enter&lt;/b&gt;、ダブルクリック&lt;/td&gt;&lt;td&gt;経路を確定&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Esc&lt;/b&gt;&lt;/td&gt;&lt;td&gt;描画を取り消す&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Delete&lt;/b&gt;&lt;/td&gt;&lt;td&gt;選択した頂点、または選択した経路を削除&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+Z&lt;/b&gt;, &lt;b&gt;Ctrl+Y&lt;/b&gt;&lt;/td&gt;&lt;td&gt;元に戻す、やり直す&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+G&lt;/b&gt;&lt;/td&gt;&lt;td&gt;グリッドにスナップ&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;F&lt;/b&gt;, &lt;b&gt;T&lt;/b&gt;, &lt;b&gt;3&lt;/b&gt;&lt;/td&gt;&lt;td&gt;全体表示、上面ビュー、3D ビュー&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;+&lt;/b&gt;, &lt;b&gt;-&lt;/b&gt;、ホイール&lt;/td&gt;&lt;td&gt;拡大縮小&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+M&lt;/b&gt;&lt;/td&gt;&lt;td&gt;地図を構築&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+Shift+G&lt;/b&gt;, &lt;b&gt;Ctrl+Shift+E&lt;/b&gt;&lt;/td&gt;&lt;td&gt;選択した経路のビュー生成、評価&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+.&lt;/b&gt;&lt;/td&gt;&lt;td&gt;実行中のジョブをキャンセル&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</translation>
    </message>
    <message>
        <source>Keyboard shortcuts</source>
        <translation>キーボードショートカット</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Getting started&lt;/b&gt;&lt;/p&gt;&lt;ol&gt;&lt;li&gt;The campus demo builds its dataset and map in the background (status bar).&lt;/li&gt;&lt;li&gt;Draw a route (Ctrl+R): click vertices on the map, Enter finishes. The Select tool (S) moves vertices; the Routes dock edits them numerically.&lt;/li&gt;&lt;li&gt;Save the project (Ctrl+S), then Generate views, Evaluate and Export with the buttons under the route list; the line under them says what is missing.&lt;/li&gt;&lt;/ol&gt;&lt;p&gt;Help &amp;gt; Keyboard shortcuts lists the keys.&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;はじめに&lt;/b&gt;&lt;/p&gt;&lt;ol&gt;&lt;li&gt;キャンパスのデモはデータセットと地図をバックグラウンドで構築します (ステータスバー)。&lt;/li&gt;&lt;li&gt;経路を描きます (Ctrl+R): 地図上で頂点をクリックし、Enter で確定します。選択ツール (S) で頂点を移動し、経路ドックで数値を編集できます。&lt;/li&gt;&lt;li&gt;プロジェクトを保存し (Ctrl+S)、経路一覧の下のボタンでビューの生成・評価・書き出しを行います。その下の行に足りないものが表示されます。&lt;/li&gt;&lt;/ol&gt;&lt;p&gt;ヘルプ &amp;gt; キーボードショートカットにキー操作の一覧があります。&lt;/p&gt;</translation>
    </message>
    <message>
        <source>Getting started</source>
        <translation>はじめに</translation>
    </message>
    <message>
        <source>&amp;Save</source>
        <translation>保存(&amp;S)</translation>
    </message>
    <message>
        <source>&amp;Discard</source>
        <translation>破棄(&amp;D)</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>キャンセル</translation>
    </message>
    <message>
        <source>Route %1 runs through a building near (%2, %3) m: no camera can stand there</source>
        <translation>経路 %1 は (%2, %3) m 付近で建物を通っています: そこにはカメラを置けません</translation>
    </message>
    <message>
        <source>&lt;table&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;M&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Measure a distance: click two points; Esc clears&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+Shift+C&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Coverage: where views can be generated well&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</source>
        <translation>&lt;table&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;M&lt;/b&gt;&lt;/td&gt;&lt;td&gt;距離の計測: 2点をクリック、Esc で消去&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+Shift+C&lt;/b&gt;&lt;/td&gt;&lt;td&gt;カバレッジ: 視野画像をうまく生成できる場所&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</translation>
    </message>
    <message>
        <source>&lt;table&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+I&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Images: click a keyframe or a map point to see its images; the slider scrubs through the acquisition&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</source>
        <translation>&lt;table&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Ctrl+I&lt;/b&gt;&lt;/td&gt;&lt;td&gt;画像: キーフレームかマップ点をクリックするとその画像を表示。スライダーで取得走行をたどる&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</translation>
    </message>
</context>
<context>
    <name>ObjectClass</name>
    <message>
        <source>tree</source>
        <translation>樹木</translation>
    </message>
    <message>
        <source>building</source>
        <translation>建物</translation>
    </message>
    <message>
        <source>uniform</source>
        <translation>一様 (地面・道路・芝生)</translation>
    </message>
</context>
<context>
    <name>QObject</name>
    <message>
        <source>evaluation cancelled; the previous figures are kept</source>
        <translation>評価をキャンセルしました (以前の数値を保持しています)</translation>
    </message>
    <message>
        <source>evaluation failed: %1</source>
        <translation>評価に失敗しました: %1</translation>
    </message>
    <message>
        <source>sky: unmarked</source>
        <translation>空: マークなし</translation>
    </message>
    <message>
        <source>label window %1</source>
        <translation>ウィンドウ %1 にラベル付け</translation>
    </message>
    <message>
        <source>label %1 windows</source>
        <translation>%1 個のウィンドウにラベル付け</translation>
    </message>
    <message>
        <source>training cancelled; nothing was written</source>
        <translation>学習をキャンセルしました (何も書き込まれていません)</translation>
    </message>
    <message>
        <source>training failed: %1</source>
        <translation>学習に失敗しました: %1</translation>
    </message>
</context>
<context>
    <name>Stage</name>
    <message>
        <source>building the world</source>
        <translation>ワールドを構築中</translation>
    </message>
    <message>
        <source>checksums</source>
        <translation>チェックサム</translation>
    </message>
    <message>
        <source>counting frames</source>
        <translation>フレームを数えています</translation>
    </message>
    <message>
        <source>done</source>
        <translation>完了</translation>
    </message>
    <message>
        <source>evaluating</source>
        <translation>評価中</translation>
    </message>
    <message>
        <source>features</source>
        <translation>特徴量</translation>
    </message>
    <message>
        <source>flow points</source>
        <translation>フロー点</translation>
    </message>
    <message>
        <source>generating views</source>
        <translation>ビューを生成中</translation>
    </message>
    <message>
        <source>importing images</source>
        <translation>画像を取り込み中</translation>
    </message>
    <message>
        <source>importing</source>
        <translation>取り込み中</translation>
    </message>
    <message>
        <source>indexing map points</source>
        <translation>地図の点を索引付け中</translation>
    </message>
    <message>
        <source>loading keyframe images</source>
        <translation>キーフレーム画像を読み込み中</translation>
    </message>
    <message>
        <source>loading the map</source>
        <translation>地図を読み込み中</translation>
    </message>
    <message>
        <source>localizing</source>
        <translation>自己位置推定中</translation>
    </message>
    <message>
        <source>location SVMs</source>
        <translation>地点 SVM</translation>
    </message>
    <message>
        <source>map loaded</source>
        <translation>地図を読み込みました</translation>
    </message>
    <message>
        <source>matching</source>
        <translation>照合中</translation>
    </message>
    <message>
        <source>object recognition</source>
        <translation>物体認識</translation>
    </message>
    <message>
        <source>packing views</source>
        <translation>ビューをまとめています</translation>
    </message>
    <message>
        <source>reading labelled windows</source>
        <translation>ラベル付きウィンドウを読み込み中</translation>
    </message>
    <message>
        <source>reading package</source>
        <translation>パッケージを読み込み中</translation>
    </message>
    <message>
        <source>rendering frames</source>
        <translation>フレームを描画中</translation>
    </message>
    <message>
        <source>rendering the test inputs</source>
        <translation>テスト入力を描画中</translation>
    </message>
    <message>
        <source>saving the models</source>
        <translation>モデルを保存中</translation>
    </message>
    <message>
        <source>saving the views</source>
        <translation>ビューを保存中</translation>
    </message>
    <message>
        <source>svm cross-validation</source>
        <translation>SVM の交差検証</translation>
    </message>
    <message>
        <source>svm training</source>
        <translation>SVM の学習</translation>
    </message>
    <message>
        <source>tracking</source>
        <translation>追跡中</translation>
    </message>
    <message>
        <source>triangulating</source>
        <translation>三角測量中</translation>
    </message>
    <message>
        <source>validating package</source>
        <translation>パッケージを検証中</translation>
    </message>
    <message>
        <source>views</source>
        <translation>ビュー</translation>
    </message>
    <message>
        <source>writing dataset</source>
        <translation>データセットを書き出し中</translation>
    </message>
    <message>
        <source>writing map</source>
        <translation>地図を書き出し中</translation>
    </message>
    <message>
        <source>writing package</source>
        <translation>パッケージを書き出し中</translation>
    </message>
    <message>
        <source>writing the dataset</source>
        <translation>データセットを書き出し中</translation>
    </message>
    <message>
        <source>predicting coverage</source>
        <translation>カバレッジを予測中</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::AboutDialog</name>
    <message>
        <source>About ViewSeq Studio</source>
        <translation>ViewSeq Studio について</translation>
    </message>
    <message>
        <source>&lt;h3&gt;ViewSeq Studio %1&lt;/h3&gt;&lt;p&gt;View sequence generation for view-based outdoor navigation: map a route, author new routes on the map, generate the views a robot will see and evaluate localisation with them.&lt;/p&gt;</source>
        <translation>&lt;h3&gt;ViewSeq Studio %1&lt;/h3&gt;&lt;p&gt;視覚ベース屋外ナビゲーションのためのビューシーケンス生成: 経路の地図を作り、地図上に新しい経路を作成し、ロボットが見るビューを生成して、それを用いた自己位置推定を評価します。&lt;/p&gt;</translation>
    </message>
    <message>
        <source>About text</source>
        <translation>説明文</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::EvaluationPanel</name>
    <message>
        <source>Evaluate route</source>
        <translation>経路を評価</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>キャンセル</translation>
    </message>
    <message>
        <source>Export report...</source>
        <translation>レポートを書き出す...</translation>
    </message>
    <message>
        <source>method</source>
        <translation>手法</translation>
    </message>
    <message>
        <source>recognition rate %</source>
        <translation>認識率 %</translation>
    </message>
    <message>
        <source>highest-score rate %</source>
        <translation>最高スコア率 %</translation>
    </message>
    <message>
        <source>paper: recognition %</source>
        <translation>論文: 認識率 %</translation>
    </message>
    <message>
        <source>paper: highest score %</source>
        <translation>論文: 最高スコア率 %</translation>
    </message>
    <message>
        <source>belief over time: rows = locations, columns = test frames; outlined cell = true location</source>
        <translation>信念の時間変化: 行 = 地点、列 = テストフレーム、枠付きのセル = 真の地点</translation>
    </message>
    <message>
        <source>Generate the route&apos;s views first: nothing to evaluate.</source>
        <translation>先に経路のビューを生成してください: 評価するものがありません。</translation>
    </message>
    <message>
        <source>evaluating...</source>
        <translation>評価中...</translation>
    </message>
    <message>
        <source>evaluation finished</source>
        <translation>評価が完了しました</translation>
    </message>
    <message>
        <source>Export evaluation report</source>
        <translation>評価レポートを書き出す</translation>
    </message>
    <message>
        <source>report written to %1</source>
        <translation>レポートを %1 に書き出しました</translation>
    </message>
    <message>
        <source>export failed: %1</source>
        <translation>書き出しに失敗しました: %1</translation>
    </message>
    <message>
        <source>location</source>
        <translation>地点</translation>
    </message>
    <message>
        <source>%1 recognised</source>
        <translation>%1 認識</translation>
    </message>
    <message>
        <source>%1 highest</source>
        <translation>%1 最高</translation>
    </message>
    <message>
        <source>belief over time: %1</source>
        <translation>信念の時間変化: %1</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::HomographyInspector</name>
    <message>
        <source>No colouring</source>
        <translation>色分けなし</translation>
    </message>
    <message>
        <source>Colour by rule</source>
        <translation>規則で色分け</translation>
    </message>
    <message>
        <source>Colour by number of points</source>
        <translation>点の数で色分け</translation>
    </message>
    <message>
        <source>Colour by source keyframe</source>
        <translation>元のキーフレームで色分け</translation>
    </message>
    <message>
        <source>Windows:</source>
        <translation>ウィンドウ:</translation>
    </message>
    <message>
        <source>no generated view</source>
        <translation>生成されたビューがありません</translation>
    </message>
    <message>
        <source>Window</source>
        <translation>ウィンドウ</translation>
    </message>
    <message>
        <source>Click a window of the view.</source>
        <translation>ビューのウィンドウをクリックしてください。</translation>
    </message>
    <message>
        <source>Homography (window pixel to source view pixel)</source>
        <translation>ホモグラフィ (ウィンドウの画素から元ビューの画素へ)</translation>
    </message>
    <message>
        <source>Source keyframe</source>
        <translation>元のキーフレーム</translation>
    </message>
    <message>
        <source>no source</source>
        <translation>元画像なし</translation>
    </message>
    <message>
        <source>0 points</source>
        <translation>0 点</translation>
    </message>
    <message>
        <source>%1 points (log scale)</source>
        <translation>%1 点 (対数目盛)</translation>
    </message>
    <message>
        <source>none</source>
        <translation>なし</translation>
    </message>
    <message>
        <source>keyframe %1</source>
        <translation>キーフレーム %1</translation>
    </message>
    <message>
        <source>... (%1 keyframes)</source>
        <translation>... (%1 キーフレーム)</translation>
    </message>
    <message>
        <source>No generated view.</source>
        <translation>生成されたビューがありません。</translation>
    </message>
    <message>
        <source>Click a window of the view (%1 windows).</source>
        <translation>ビューのウィンドウをクリックしてください (%1 ウィンドウ)。</translation>
    </message>
    <message>
        <source>window %1</source>
        <translation>ウィンドウ %1</translation>
    </message>
    <message>
        <source>rectangle: x %1, y %2, %3 x %4 px</source>
        <translation>矩形: x %1, y %2, %3 x %4 px</translation>
    </message>
    <message>
        <source>points: %1</source>
        <translation>点: %1</translation>
    </message>
    <message>
        <source>plane depth: %1 m</source>
        <translation>平面の奥行き: %1 m</translation>
    </message>
    <message>
        <source>plane depth: none</source>
        <translation>平面の奥行き: なし</translation>
    </message>
    <message>
        <source>rule: %1</source>
        <translation>規則: %1</translation>
    </message>
    <message>
        <source>source: keyframe %1</source>
        <translation>元画像: キーフレーム %1</translation>
    </message>
    <message>
        <source>distance to patch: %1 m</source>
        <translation>パッチまでの距離: %1 m</translation>
    </message>
    <message>
        <source>patch partly outside the source image</source>
        <translation>パッチの一部が元画像の外にあります</translation>
    </message>
    <message>
        <source>line of sight: %1 map points in the way</source>
        <translation>視線上のマップ点: %1</translation>
    </message>
    <message>
        <source>direction angle: %1 deg</source>
        <translation>方向の角度: %1 度</translation>
    </message>
    <message>
        <source>source: none</source>
        <translation>元画像: なし</translation>
    </message>
    <message>
        <source>unfilled pixels: %1</source>
        <translation>未充填の画素: %1</translation>
    </message>
    <message>
        <source>tilted plane: n (%1, %2, %3), d %4 m</source>
        <translation>傾いた平面: 法線 (%1, %2, %3)、距離 %4 m</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::ImageBrowser</name>
    <message>
        <source>Click a keyframe or a map point on the map to see its images; the slider runs through the acquisition.</source>
        <translation>地図上のキーフレームかマップ点をクリックすると画像を表示します。スライダーで取得走行をたどれます。</translation>
    </message>
    <message>
        <source>Acquisition image</source>
        <translation>取得画像</translation>
    </message>
    <message>
        <source>Images that observed the point</source>
        <translation>この点を観測した画像</translation>
    </message>
    <message>
        <source>The images that observed the clicked map point, nearest first</source>
        <translation>クリックしたマップ点を観測した画像 (近い順)</translation>
    </message>
    <message>
        <source>Time</source>
        <translation>時刻</translation>
    </message>
    <message>
        <source>Acquisition time</source>
        <translation>取得時刻</translation>
    </message>
    <message>
        <source>Scrub through the acquisition run: the map marks the frame</source>
        <translation>取得走行をたどる: 地図にそのフレームを表示します</translation>
    </message>
    <message>
        <source>Frame %1: the image %2 cannot be read</source>
        <translation>フレーム %1: 画像 %2 を読み込めません</translation>
    </message>
    <message>
        <source>Frame %1 at (%2, %3) m, t = %4 s</source>
        <translation>フレーム %1 (%2, %3) m, t = %4 秒</translation>
    </message>
    <message>
        <source>frame %1, %2 m</source>
        <translation>フレーム %1, %2 m</translation>
    </message>
    <message>
        <source>Map point %1 at (%2, %3, %4) m</source>
        <translation>マップ点 %1 (%2, %3, %4) m</translation>
    </message>
    <message>
        <source>%1: no keyframe sees it</source>
        <translation>%1: これを見るキーフレームはありません</translation>
    </message>
    <message>
        <source>%1: seen in %2 images (nearest first)</source>
        <translation>%1: %2 枚の画像に写っています (近い順)</translation>
    </message>
    <message>
        <source>%1 frames</source>
        <translation>%1 フレーム</translation>
    </message>
    <message>
        <source>%1 / %2  %3 s</source>
        <translation>%1 / %2  %3 秒</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::ImportDialog</name>
    <message>
        <source>Import data</source>
        <translation>データのインポート</translation>
    </message>
    <message>
        <source>Folder of equirectangular images</source>
        <translation>正距円筒画像のフォルダ</translation>
    </message>
    <message>
        <source>360 video (equirectangular)</source>
        <translation>360度動画（正距円筒）</translation>
    </message>
    <message>
        <source>COLMAP model (text or binary)</source>
        <translation>COLMAP モデル（テキストまたはバイナリ）</translation>
    </message>
    <message>
        <source>EuRoC / ASL folder</source>
        <translation>EuRoC / ASL フォルダ</translation>
    </message>
    <message>
        <source>TUM RGB-D folder</source>
        <translation>TUM RGB-D フォルダ</translation>
    </message>
    <message>
        <source>Kind:</source>
        <translation>種類:</translation>
    </message>
    <message>
        <source>Browse...</source>
        <translation>参照...</translation>
    </message>
    <message>
        <source>Choose a file</source>
        <translation>ファイルを選択</translation>
    </message>
    <message>
        <source>Choose a folder</source>
        <translation>フォルダを選択</translation>
    </message>
    <message>
        <source>Source:</source>
        <translation>入力:</translation>
    </message>
    <message>
        <source>Dataset folder to write:</source>
        <translation>書き出すデータセットフォルダ:</translation>
    </message>
    <message>
        <source>equirectangular from the image size</source>
        <translation>画像サイズから正距円筒</translation>
    </message>
    <message>
        <source>Camera:</source>
        <translation>カメラ:</translation>
    </message>
    <message>
        <source>Odometry CSV:</source>
        <translation>オドメトリ CSV:</translation>
    </message>
    <message>
        <source>GPS CSV:</source>
        <translation>GPS CSV:</translation>
    </message>
    <message>
        <source>One frame every (0 = all):</source>
        <translation>フレーム間隔（0 = すべて）:</translation>
    </message>
    <message>
        <source> s</source>
        <translation> 秒</translation>
    </message>
    <message>
        <source>Or one frame every (needs poses):</source>
        <translation>または移動距離ごと（姿勢が必要）:</translation>
    </message>
    <message>
        <source> m</source>
        <translation> m</translation>
    </message>
    <message>
        <source>Time of the first frame:</source>
        <translation>最初のフレームの時刻:</translation>
    </message>
    <message>
        <source>Images per second:</source>
        <translation>毎秒の画像数:</translation>
    </message>
    <message>
        <source> Hz</source>
        <translation> Hz</translation>
    </message>
    <message>
        <source>Import</source>
        <translation>インポート</translation>
    </message>
    <message>
        <source>required, e.g. pinhole:640x480:fx=..,fy=..</source>
        <translation>必須（例: pinhole:640x480:fx=..,fy=..）</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::LayerPanel</name>
    <message>
        <source>Map points</source>
        <translation>地図の点</translation>
    </message>
    <message>
        <source>Estimated trajectory</source>
        <translation>推定軌跡</translation>
    </message>
    <message>
        <source>Ground-truth trajectory</source>
        <translation>真値の軌跡</translation>
    </message>
    <message>
        <source>Keyframes</source>
        <translation>キーフレーム</translation>
    </message>
    <message>
        <source>World geometry</source>
        <translation>ワールドの形状</translation>
    </message>
    <message>
        <source>Routes</source>
        <translation>経路</translation>
    </message>
    <message>
        <source>Locations</source>
        <translation>地点</translation>
    </message>
    <message>
        <source>Grid</source>
        <translation>グリッド</translation>
    </message>
    <message>
        <source>Scale bar</source>
        <translation>縮尺バー</translation>
    </message>
    <message>
        <source>Axes</source>
        <translation>座標軸</translation>
    </message>
    <message>
        <source>Layers</source>
        <translation>レイヤー</translation>
    </message>
    <message>
        <source>Show or hide: %1</source>
        <translation>表示の切り替え: %1</translation>
    </message>
    <message>
        <source>Height</source>
        <translation>高さ</translation>
    </message>
    <message>
        <source>Observation count</source>
        <translation>観測回数</translation>
    </message>
    <message>
        <source>Plain (image colour)</source>
        <translation>そのまま (画像の色)</translation>
    </message>
    <message>
        <source>Point colouring</source>
        <translation>点の色分け</translation>
    </message>
    <message>
        <source>How map points are coloured</source>
        <translation>地図の点の色の付け方</translation>
    </message>
    <message>
        <source>Colour by</source>
        <translation>色分け</translation>
    </message>
    <message>
        <source> px</source>
        <translation> px</translation>
    </message>
    <message>
        <source>Point size</source>
        <translation>点の大きさ</translation>
    </message>
    <message>
        <source>Size of map points on screen</source>
        <translation>画面上の地図の点の大きさ</translation>
    </message>
    <message>
        <source> m</source>
        <translation> m</translation>
    </message>
    <message>
        <source>Grid spacing</source>
        <translation>グリッド間隔</translation>
    </message>
    <message>
        <source>Grid spacing, also the step of vertex snapping</source>
        <translation>グリッド間隔 (頂点スナップの刻みでもあります)</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::LivePreview</name>
    <message>
        <source>Proposed</source>
        <translation>提案手法</translation>
    </message>
    <message>
        <source>drag a location on the map</source>
        <translation>地図上の地点をドラッグしてください</translation>
    </message>
    <message>
        <source>Scaling</source>
        <translation>スケーリング</translation>
    </message>
    <message>
        <source>preview %1 views/s (generation %2 ms, %3 stale positions skipped)</source>
        <translation>プレビュー %1 ビュー/秒 (生成 %2 ms、古い位置 %3 件を省略)</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::LogPanel</name>
    <message>
        <source>Log</source>
        <translation>ログ</translation>
    </message>
    <message>
        <source>Messages of the engine and of background jobs</source>
        <translation>エンジンとバックグラウンドジョブのメッセージ</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::MainWindow</name>
    <message>
        <source>Layers</source>
        <translation>レイヤー</translation>
    </message>
    <message>
        <source>Routes</source>
        <translation>経路</translation>
    </message>
    <message>
        <source>Log</source>
        <translation>ログ</translation>
    </message>
    <message>
        <source>Job progress</source>
        <translation>ジョブの進捗</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>キャンセル</translation>
    </message>
    <message>
        <source>Cancel the running job; the project stays as it was</source>
        <translation>実行中のジョブをキャンセルします (プロジェクトは元のままです)</translation>
    </message>
    <message>
        <source>Cancel job</source>
        <translation>ジョブをキャンセル</translation>
    </message>
    <message>
        <source>&amp;New project</source>
        <translation>新規プロジェクト(&amp;N)</translation>
    </message>
    <message>
        <source>Start an empty project</source>
        <translation>空のプロジェクトを始めます</translation>
    </message>
    <message>
        <source>&amp;Open...</source>
        <translation>開く(&amp;O)...</translation>
    </message>
    <message>
        <source>Open a project, a dataset folder or a Strecha scene</source>
        <translation>プロジェクト、データセットフォルダ、または Strecha シーンを開きます</translation>
    </message>
    <message>
        <source>&amp;Save</source>
        <translation>保存(&amp;S)</translation>
    </message>
    <message>
        <source>Save the project</source>
        <translation>プロジェクトを保存します</translation>
    </message>
    <message>
        <source>Save &amp;as...</source>
        <translation>名前を付けて保存(&amp;A)...</translation>
    </message>
    <message>
        <source>Save the project under a new name</source>
        <translation>新しい名前でプロジェクトを保存します</translation>
    </message>
    <message>
        <source>&amp;Import routes...</source>
        <translation>経路の読み込み(&amp;I)...</translation>
    </message>
    <message>
        <source>Add routes from a JSON or CSV file</source>
        <translation>JSON または CSV ファイルから経路を追加します</translation>
    </message>
    <message>
        <source>Export routes as &amp;JSON...</source>
        <translation>経路を JSON で書き出す(&amp;J)...</translation>
    </message>
    <message>
        <source>Write the routes in the engine&apos;s JSON format</source>
        <translation>エンジンの JSON 形式で経路を書き出します</translation>
    </message>
    <message>
        <source>Export routes as &amp;CSV...</source>
        <translation>経路を CSV で書き出す(&amp;C)...</translation>
    </message>
    <message>
        <source>Write the route vertices as CSV</source>
        <translation>経路の頂点を CSV で書き出します</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>終了(&amp;Q)</translation>
    </message>
    <message>
        <source>Quit ViewSeq Studio</source>
        <translation>ViewSeq Studio を終了します</translation>
    </message>
    <message>
        <source>&amp;Undo</source>
        <translation>元に戻す(&amp;U)</translation>
    </message>
    <message>
        <source>&amp;Redo</source>
        <translation>やり直す(&amp;R)</translation>
    </message>
    <message>
        <source>&amp;Draw route</source>
        <translation>経路を描く(&amp;D)</translation>
    </message>
    <message>
        <source>Ctrl+R</source>
        <translation>Ctrl+R</translation>
    </message>
    <message>
        <source>Draw a new route: click to add vertices</source>
        <translation>新しい経路を描きます: クリックで頂点を追加</translation>
    </message>
    <message>
        <source>&amp;Finish route</source>
        <translation>経路を確定(&amp;F)</translation>
    </message>
    <message>
        <source>Finish the route being drawn (Enter)</source>
        <translation>描いている経路を確定します (Enter)</translation>
    </message>
    <message>
        <source>Ca&amp;ncel drawing</source>
        <translation>描画を取り消す(&amp;N)</translation>
    </message>
    <message>
        <source>Discard the route being drawn (Esc)</source>
        <translation>描いている経路を破棄します (Esc)</translation>
    </message>
    <message>
        <source>&amp;Snap to grid</source>
        <translation>グリッドにスナップ(&amp;S)</translation>
    </message>
    <message>
        <source>Ctrl+G</source>
        <translation>Ctrl+G</translation>
    </message>
    <message>
        <source>Round vertices to the grid</source>
        <translation>頂点をグリッドに合わせます</translation>
    </message>
    <message>
        <source>&amp;Fit all</source>
        <translation>全体を表示(&amp;F)</translation>
    </message>
    <message>
        <source>F</source>
        <translation>F</translation>
    </message>
    <message>
        <source>Show everything</source>
        <translation>すべてを表示します</translation>
    </message>
    <message>
        <source>&amp;Top view</source>
        <translation>上面図(&amp;T)</translation>
    </message>
    <message>
        <source>T</source>
        <translation>T</translation>
    </message>
    <message>
        <source>Orthographic view from above</source>
        <translation>上からの正射投影ビュー</translation>
    </message>
    <message>
        <source>&amp;3D view</source>
        <translation>3D ビュー(&amp;3)</translation>
    </message>
    <message>
        <source>3</source>
        <translation>3</translation>
    </message>
    <message>
        <source>Perspective view; right drag rotates</source>
        <translation>透視投影ビュー (右ドラッグで回転)</translation>
    </message>
    <message>
        <source>Zoom &amp;in</source>
        <translation>拡大(&amp;I)</translation>
    </message>
    <message>
        <source>Zoom in</source>
        <translation>拡大</translation>
    </message>
    <message>
        <source>Zoom &amp;out</source>
        <translation>縮小(&amp;O)</translation>
    </message>
    <message>
        <source>Zoom out</source>
        <translation>縮小</translation>
    </message>
    <message>
        <source>&amp;Simulate acquisition</source>
        <translation>取得走行をシミュレーション(&amp;S)</translation>
    </message>
    <message>
        <source>Render the acquisition route of the world into a dataset</source>
        <translation>ワールドの取得経路をレンダリングしてデータセットにします</translation>
    </message>
    <message>
        <source>Build &amp;map</source>
        <translation>地図を構築(&amp;M)</translation>
    </message>
    <message>
        <source>Ctrl+M</source>
        <translation>Ctrl+M</translation>
    </message>
    <message>
        <source>Build the map from the dataset</source>
        <translation>データセットから地図を構築します</translation>
    </message>
    <message>
        <source>&amp;Cancel job</source>
        <translation>ジョブをキャンセル(&amp;C)</translation>
    </message>
    <message>
        <source>Ctrl+.</source>
        <translation>Ctrl+.</translation>
    </message>
    <message>
        <source>Cancel the running job</source>
        <translation>実行中のジョブをキャンセルします</translation>
    </message>
    <message>
        <source>&amp;About ViewSeq Studio</source>
        <translation>ViewSeq Studio について(&amp;A)</translation>
    </message>
    <message>
        <source>Versions and licence</source>
        <translation>バージョンとライセンス</translation>
    </message>
    <message>
        <source>Open project or dataset</source>
        <translation>プロジェクトまたはデータセットを開く</translation>
    </message>
    <message>
        <source>Import routes</source>
        <translation>経路の読み込み</translation>
    </message>
    <message>
        <source>Routes (*.json *.csv)</source>
        <translation>経路 (*.json *.csv)</translation>
    </message>
    <message>
        <source>Import failed</source>
        <translation>読み込みに失敗しました</translation>
    </message>
    <message>
        <source>Export routes</source>
        <translation>経路の書き出し</translation>
    </message>
    <message>
        <source>CSV (*.csv)</source>
        <translation>CSV (*.csv)</translation>
    </message>
    <message>
        <source>JSON (*.json)</source>
        <translation>JSON (*.json)</translation>
    </message>
    <message>
        <source>Routes written to %1</source>
        <translation>経路を %1 に書き出しました</translation>
    </message>
    <message>
        <source>Export failed</source>
        <translation>書き出しに失敗しました</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>ファイル(&amp;F)</translation>
    </message>
    <message>
        <source>Open &amp;recent</source>
        <translation>最近使ったファイル(&amp;R)</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>編集(&amp;E)</translation>
    </message>
    <message>
        <source>&amp;Route</source>
        <translation>経路(&amp;R)</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>表示(&amp;V)</translation>
    </message>
    <message>
        <source>&amp;Jobs</source>
        <translation>ジョブ(&amp;J)</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>ヘルプ(&amp;H)</translation>
    </message>
    <message>
        <source>Main</source>
        <translation>メイン</translation>
    </message>
    <message>
        <source>%1 finished</source>
        <translation>%1 が完了しました</translation>
    </message>
    <message>
        <source>%1 cancelled; nothing was changed</source>
        <translation>%1 をキャンセルしました (何も変更されていません)</translation>
    </message>
    <message>
        <source>%1 failed</source>
        <translation>%1 に失敗しました</translation>
    </message>
    <message>
        <source>Opened %1</source>
        <translation>%1 を開きました</translation>
    </message>
    <message>
        <source>Cannot open %1</source>
        <translation>%1 を開けません</translation>
    </message>
    <message>
        <source>Saved %1</source>
        <translation>%1 を保存しました</translation>
    </message>
    <message>
        <source>Cannot save %1</source>
        <translation>%1 を保存できません</translation>
    </message>
    <message>
        <source>Open image...</source>
        <translation>画像を開く...</translation>
    </message>
    <message>
        <source>Save window labels...</source>
        <translation>ウィンドウラベルを保存...</translation>
    </message>
    <message>
        <source>View comparison</source>
        <translation>ビューの比較</translation>
    </message>
    <message>
        <source>Homography inspector</source>
        <translation>ホモグラフィ検査</translation>
    </message>
    <message>
        <source>Live preview</source>
        <translation>ライブプレビュー</translation>
    </message>
    <message>
        <source>Window labelling</source>
        <translation>ウィンドウのラベル付け</translation>
    </message>
    <message>
        <source>Evaluation</source>
        <translation>評価</translation>
    </message>
    <message>
        <source>&amp;Inspect</source>
        <translation>検査(&amp;I)</translation>
    </message>
    <message>
        <source>Needs a map and a drawn route.</source>
        <translation>地図と描かれた経路が必要です。</translation>
    </message>
    <message>
        <source>Compare views</source>
        <translation>ビューを比較</translation>
    </message>
    <message>
        <source>markers: object recogniser</source>
        <translation>マーカー: 物体認識器</translation>
    </message>
    <message>
        <source>markers: label images (no object model in the project)</source>
        <translation>マーカー: ラベル画像 (プロジェクトに物体モデルがありません)</translation>
    </message>
    <message>
        <source>window %1: %2 points in its frustum, source keyframe %3</source>
        <translation>ウィンドウ %1: 視錐台内の点 %2、元のキーフレーム %3</translation>
    </message>
    <message>
        <source>Open image to label</source>
        <translation>ラベルを付ける画像を開く</translation>
    </message>
    <message>
        <source>Images (*.png *.jpg *.jpeg *.tif)</source>
        <translation>画像 (*.png *.jpg *.jpeg *.tif)</translation>
    </message>
    <message>
        <source>Save window labels</source>
        <translation>ウィンドウラベルを保存</translation>
    </message>
    <message>
        <source>Window labels (*.json)</source>
        <translation>ウィンドウラベル (*.json)</translation>
    </message>
    <message>
        <source>Export route &amp;package...</source>
        <translation>経路パッケージの書き出し(&amp;P)...</translation>
    </message>
    <message>
        <source>Write a trained route package (.vsroute) a robot can navigate with</source>
        <translation>ロボットが走行に使える学習済み経路パッケージ (.vsroute) を書き出します</translation>
    </message>
    <message>
        <source>Export route package</source>
        <translation>経路パッケージの書き出し</translation>
    </message>
    <message>
        <source>Route packages (*.vsroute)</source>
        <translation>経路パッケージ (*.vsroute)</translation>
    </message>
    <message>
        <source>Save the project first.</source>
        <translation>先にプロジェクトを保存してください。</translation>
    </message>
    <message>
        <source>Wrote %1 (%2 KiB, %3 locations)</source>
        <translation>%1 を書き出しました (%2 KiB、%3 地点)</translation>
    </message>
    <message>
        <source>&amp;Generate views</source>
        <translation>画像の生成(&amp;G)</translation>
    </message>
    <message>
        <source>Ctrl+Shift+G</source>
        <translation>Ctrl+Shift+G</translation>
    </message>
    <message>
        <source>Ctrl+Shift+E</source>
        <translation>Ctrl+Shift+E</translation>
    </message>
    <message>
        <source>Projects, route packages and datasets (*.vsproj *.vsroute dataset.json);;All files (*)</source>
        <translation>プロジェクト、経路パッケージ、データセット (*.vsproj *.vsroute dataset.json);;すべてのファイル (*)</translation>
    </message>
    <message>
        <source>Opened route package %1 read-only: %2 locations, %3 views</source>
        <translation>経路パッケージ %1 を読み取り専用で開きました: %2 地点、%3 の画像</translation>
    </message>
    <message>
        <source>Package views</source>
        <translation>パッケージの画像</translation>
    </message>
    <message>
        <source>Opened %1 with the map %2</source>
        <translation>%1 を地図 %2 とともに開きました</translation>
    </message>
    <message>
        <source>Import &amp;data...</source>
        <translation>データのインポート(&amp;D)...</translation>
    </message>
    <message>
        <source>Import a COLMAP model, EuRoC or TUM RGB-D sequence, a folder of panoramas or a 360 video as a dataset</source>
        <translation>COLMAP モデル、EuRoC または TUM RGB-D のシーケンス、パノラマ画像のフォルダ、360度動画をデータセットとして取り込む</translation>
    </message>
    <message>
        <source>Import %1</source>
        <translation>インポート（%1）</translation>
    </message>
    <message>
        <source>Ctrl+Y</source>
        <translation>Ctrl+Y</translation>
    </message>
    <message>
        <source>&amp;Select</source>
        <translation>選択(&amp;S)</translation>
    </message>
    <message>
        <source>S</source>
        <translation>S</translation>
    </message>
    <message>
        <source>Select a route, vertex or location; drag to move, Delete removes</source>
        <translation>経路・頂点・地点を選択します。ドラッグで移動、Delete で削除</translation>
    </message>
    <message>
        <source>&amp;Reset layout</source>
        <translation>レイアウトを元に戻す(&amp;R)</translation>
    </message>
    <message>
        <source>Put the docks back where they were at the first start</source>
        <translation>ドックを最初の起動時の配置に戻します</translation>
    </message>
    <message>
        <source>&amp;Keyboard shortcuts</source>
        <translation>キーボードショートカット(&amp;K)</translation>
    </message>
    <message>
        <source>F1</source>
        <translation>F1</translation>
    </message>
    <message>
        <source>The keys of the map and the tools</source>
        <translation>地図とツールのキー操作</translation>
    </message>
    <message>
        <source>&amp;Getting started</source>
        <translation>はじめに(&amp;G)</translation>
    </message>
    <message>
        <source>What to do first</source>
        <translation>最初にすること</translation>
    </message>
    <message>
        <source>Compare the selected route&apos;s views</source>
        <translation>選択した経路のビューを比較</translation>
    </message>
    <message>
        <source>&amp;Compare views</source>
        <translation>ビューを比較(&amp;C)</translation>
    </message>
    <message>
        <source>Generate the proposed and scaled views of the selected route&apos;s locations and compare them with the actual ones</source>
        <translation>選択した経路の地点の提案手法とスケーリングのビューを生成し、実際のビューと比較します</translation>
    </message>
    <message>
        <source>Live preview: compare a route first (Jobs &gt; Compare views) so that the map is loaded</source>
        <translation>ライブプレビュー: 地図を読み込むため、先に経路を比較してください (ジョブ &gt; ビューを比較)</translation>
    </message>
    <message>
        <source>Views of %1 to package:</source>
        <translation>パッケージにする %1 のビュー:</translation>
    </message>
    <message>
        <source>A job is running (%1).</source>
        <translation>ジョブを実行中です (%1)。</translation>
    </message>
    <message>
        <source>Select a route (click it on the map or in the list).</source>
        <translation>経路を選択してください (地図上か一覧でクリック)。</translation>
    </message>
    <message>
        <source>Route %1 has fewer than two locations: draw it longer or lower its spacing.</source>
        <translation>経路 %1 の地点が 2 つ未満です: 経路を長くするか間隔を狭めてください。</translation>
    </message>
    <message>
        <source>The project has no map yet: Build map (Jobs menu) first.</source>
        <translation>プロジェクトにまだ地図がありません: 先に地図を構築してください (ジョブメニュー)。</translation>
    </message>
    <message>
        <source>Save the project first: the views are written beside it.</source>
        <translation>先にプロジェクトを保存してください: ビューはその隣に書き出されます。</translation>
    </message>
    <message>
        <source>Route %1 has no views yet: Generate views first.</source>
        <translation>経路 %1 にはまだビューがありません: 先にビューを生成してください。</translation>
    </message>
    <message>
        <source>Route %1 changed since its views were generated: Generate views again.</source>
        <translation>経路 %1 はビューの生成後に変更されました: もう一度ビューを生成してください。</translation>
    </message>
    <message>
        <source>Route %1 has no test inputs (%2/test/&lt;location&gt;/NN.png): generate its views in a project with a world, or put recorded test images there.</source>
        <translation>経路 %1 にテスト入力がありません (%2/test/&lt;地点&gt;/NN.png): ワールドのあるプロジェクトでビューを生成するか、記録したテスト画像をそこに置いてください。</translation>
    </message>
    <message>
        <source>No object model: the route has no actual views with labels to train one, and no route of the project has models/objects.svm.</source>
        <translation>物体モデルがありません: 学習に使うラベル付きの実ビューがこの経路になく、プロジェクトのどの経路にも models/objects.svm がありません。</translation>
    </message>
    <message>
        <source>Save the project before generating views</source>
        <translation>ビューを生成する前にプロジェクトを保存</translation>
    </message>
    <message>
        <source>ViewSeq projects (*.vsproj)</source>
        <translation>ViewSeq プロジェクト (*.vsproj)</translation>
    </message>
    <message>
        <source>Generate views</source>
        <translation>ビューの生成</translation>
    </message>
    <message>
        <source>Generate views of %1</source>
        <translation>%1 のビューを生成</translation>
    </message>
    <message>
        <source>%1 views of %2 locations of %3 written to %4; next: Evaluate</source>
        <translation>%3 の %2 地点のビュー %1 枚を %4 に書き出しました。次は評価です</translation>
    </message>
    <message>
        <source>Evaluate</source>
        <translation>評価</translation>
    </message>
    <message>
        <source>&amp;Evaluate route</source>
        <translation>経路を評価(&amp;E)</translation>
    </message>
    <message>
        <source>Generate the training views (and, with a world, the test inputs) of the selected route beside the project</source>
        <translation>選択した経路の学習用ビュー (ワールドがあればテスト入力も) をプロジェクトの隣に生成します</translation>
    </message>
    <message>
        <source>Train the location SVMs on the route&apos;s views and localise its test inputs</source>
        <translation>経路のビューで地点 SVM を学習し、テスト入力の自己位置を推定します</translation>
    </message>
    <message>
        <source>Write the trained route package (.vsroute) of the selected route</source>
        <translation>選択した経路の学習済み経路パッケージ (.vsroute) を書き出します</translation>
    </message>
    <message>
        <source>Route %1 is ready to evaluate and export.</source>
        <translation>経路 %1 は評価と書き出しの準備ができています。</translation>
    </message>
    <message>
        <source>Route %1: %2</source>
        <translation>経路 %1: %2</translation>
    </message>
    <message>
        <source>The evaluation is running (Evaluation dock).</source>
        <translation>評価を実行中です (評価ドック)。</translation>
    </message>
    <message>
        <source>Test inputs of %1 (&lt;location id&gt;/NN.png)</source>
        <translation>%1 のテスト入力 (&lt;地点 ID&gt;/NN.png)</translation>
    </message>
    <message>
        <source>&amp;Measure distance</source>
        <translation>距離を計測(&amp;M)</translation>
    </message>
    <message>
        <source>M</source>
        <translation>M</translation>
    </message>
    <message>
        <source>Measure a distance on the map: click two points; Esc clears (M)</source>
        <translation>地図上の距離を計測: 2点をクリック、Esc で消去 (M)</translation>
    </message>
    <message>
        <source>Measure a distance on the map: click two points; Esc clears</source>
        <translation>地図上の距離を計測: 2点をクリック、Esc で消去</translation>
    </message>
    <message>
        <source>Distance %1 m (dx %2 m, dy %3 m)</source>
        <translation>距離 %1 m (dx %2 m, dy %3 m)</translation>
    </message>
    <message>
        <source>&amp;Coverage</source>
        <translation>カバレッジ(&amp;C)</translation>
    </message>
    <message>
        <source>Ctrl+Shift+C</source>
        <translation>Ctrl+Shift+C</translation>
    </message>
    <message>
        <source>Show where views can be generated well, predicted from the map (Ctrl+Shift+C)</source>
        <translation>視野画像をうまく生成できる場所を地図から予測して表示 (Ctrl+Shift+C)</translation>
    </message>
    <message>
        <source>Show where views can be generated well, predicted from the map</source>
        <translation>視野画像をうまく生成できる場所を地図から予測して表示</translation>
    </message>
    <message>
        <source>Route %1 leaves the mapped area near (%2, %3) m</source>
        <translation>経路 %1 は (%2, %3) m 付近で地図の範囲外に出ます</translation>
    </message>
    <message>
        <source>Route %1 leaves the covered area near (%2, %3) m</source>
        <translation>経路 %1 は (%2, %3) m 付近でカバー範囲外に出ます</translation>
    </message>
    <message>
        <source>Route %1: %2 of %3 locations poorly covered</source>
        <translation>経路 %1: %3 地点中 %2 地点のカバレッジが低い</translation>
    </message>
    <message>
        <source>Coverage needs a map: build or open one</source>
        <translation>カバレッジには地図が必要です: 地図を作成するか開いてください</translation>
    </message>
    <message>
        <source>Predict coverage</source>
        <translation>カバレッジの予測</translation>
    </message>
    <message>
        <source>Images</source>
        <translation>画像</translation>
    </message>
    <message>
        <source>Ctrl+I</source>
        <translation>Ctrl+I</translation>
    </message>
    <message>
        <source>Acquisition images: click a keyframe or a map point; scrub through the run (Ctrl+I)</source>
        <translation>取得画像: キーフレームかマップ点をクリック。走行をたどる (Ctrl+I)</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::MapView</name>
    <message>
        <source>Nothing picked</source>
        <translation>何も選択されていません</translation>
    </message>
    <message>
        <source>Map point %1 at %2</source>
        <translation>地図の点 %1 (%2)</translation>
    </message>
    <message>
        <source>Keyframe %1 at %2</source>
        <translation>キーフレーム %1 (%2)</translation>
    </message>
    <message>
        <source>Location %1 of route %2 at %3</source>
        <translation>経路 %2 の地点 %1 (%3)</translation>
    </message>
    <message>
        <source>Vertex %1 of route %2 at %3</source>
        <translation>経路 %2 の頂点 %1 (%3)</translation>
    </message>
    <message>
        <source>Ground at %1</source>
        <translation>地面 %1</translation>
    </message>
    <message>
        <source>Map view</source>
        <translation>地図ビュー</translation>
    </message>
    <message>
        <source>Map: wheel zooms, middle or left drag pans, right drag rotates in 3D view</source>
        <translation>地図: ホイールで拡大縮小、中または左ドラッグで移動、3D ビューでは右ドラッグで回転</translation>
    </message>
    <message>
        <source>x %1 m, y %2 m</source>
        <translation>x %1 m, y %2 m</translation>
    </message>
    <message>
        <source>Segment %1 of route %2 at %3</source>
        <translation>経路 %2 の区間 %1 (%3)</translation>
    </message>
    <message>
        <source>Route %1 at %2</source>
        <translation>経路 %1 (%2)</translation>
    </message>
    <message>
        <source>Coverage legend</source>
        <translation>カバレッジの凡例</translation>
    </message>
    <message>
        <source>Predicted view coverage</source>
        <translation>予測される視野カバレッジ</translation>
    </message>
    <message>
        <source>poor</source>
        <translation>低い</translation>
    </message>
    <message>
        <source>good</source>
        <translation>高い</translation>
    </message>
    <message>
        <source>route leaves the covered area</source>
        <translation>経路がカバー範囲外</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::PackageViewsPanel</name>
    <message>
        <source>Location</source>
        <translation>地点</translation>
    </message>
    <message>
        <source>Where</source>
        <translation>位置</translation>
    </message>
    <message>
        <source>No route package open</source>
        <translation>経路パッケージが開かれていません</translation>
    </message>
    <message>
        <source>%1 m, %2°</source>
        <translation>%1 m、%2°</translation>
    </message>
    <message>
        <source>, turn</source>
        <translation>、曲がり角</translation>
    </message>
    <message>
        <source>%1 m along the route, heading %2 degrees counter-clockwise from east</source>
        <translation>経路に沿って %1 m、向き: 東から反時計回りに %2 度</translation>
    </message>
    <message>
        <source>view %1</source>
        <translation>画像 %1</translation>
    </message>
    <message>
        <source>%1: not a readable PNG</source>
        <translation>%1: 読み込めない PNG です</translation>
    </message>
    <message>
        <source>%1x%2 px</source>
        <translation>%1x%2 px</translation>
    </message>
    <message>
        <source>Select a view</source>
        <translation>ビューを選択してください</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::RouteDocument</name>
    <message>
        <source>Add route %1</source>
        <translation>経路 %1 を追加</translation>
    </message>
    <message>
        <source>%1 copy</source>
        <translation>%1 のコピー</translation>
    </message>
    <message>
        <source>Duplicate route %1</source>
        <translation>経路 %1 を複製</translation>
    </message>
    <message>
        <source>Delete route %1</source>
        <translation>経路 %1 を削除</translation>
    </message>
    <message>
        <source>Rename route to %1</source>
        <translation>経路の名前を %1 に変更</translation>
    </message>
    <message>
        <source>Show route</source>
        <translation>経路を表示</translation>
    </message>
    <message>
        <source>Hide route</source>
        <translation>経路を隠す</translation>
    </message>
    <message>
        <source>Set spacing to %1 m</source>
        <translation>間隔を %1 m に設定</translation>
    </message>
    <message>
        <source>Add vertex</source>
        <translation>頂点を追加</translation>
    </message>
    <message>
        <source>Delete vertex</source>
        <translation>頂点を削除</translation>
    </message>
    <message>
        <source>Move vertex</source>
        <translation>頂点を移動</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::RouteEditor</name>
    <message>
        <source>route %1</source>
        <translation>経路 %1</translation>
    </message>
    <message>
        <source>Click to add vertices, drag to move, Delete removes, Enter finishes, Esc cancels</source>
        <translation>クリックで頂点を追加、ドラッグで移動、Delete で削除、Enter で確定、Esc で取り消し</translation>
    </message>
    <message>
        <source>Drawing cancelled</source>
        <translation>描画を取り消しました</translation>
    </message>
    <message>
        <source>Route finished: %1 m. Next: Generate views (Jobs menu)</source>
        <translation>経路を確定しました: %1 m。次はビューの生成です (ジョブメニュー)</translation>
    </message>
    <message>
        <source>Route %1 cannot be changed</source>
        <translation>経路 %1 は変更できません</translation>
    </message>
    <message>
        <source>Deleted route %1 (Ctrl+Z brings it back)</source>
        <translation>経路 %1 を削除しました (Ctrl+Z で元に戻せます)</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::RouteListPanel</name>
    <message>
        <source>Route</source>
        <translation>経路</translation>
    </message>
    <message>
        <source>Length</source>
        <translation>長さ</translation>
    </message>
    <message>
        <source>Locations</source>
        <translation>地点</translation>
    </message>
    <message>
        <source>Routes</source>
        <translation>経路</translation>
    </message>
    <message>
        <source>Routes of the project: tick to show, double-click a name to rename</source>
        <translation>プロジェクトの経路: チェックで表示、名前をダブルクリックで名前変更</translation>
    </message>
    <message>
        <source>Draw</source>
        <translation>描く</translation>
    </message>
    <message>
        <source>Draw a new route on the map (Ctrl+R)</source>
        <translation>地図上に新しい経路を描きます (Ctrl+R)</translation>
    </message>
    <message>
        <source>Draw a new route</source>
        <translation>新しい経路を描く</translation>
    </message>
    <message>
        <source>Duplicate</source>
        <translation>複製</translation>
    </message>
    <message>
        <source>Duplicate the selected route</source>
        <translation>選択した経路を複製します</translation>
    </message>
    <message>
        <source>Duplicate route</source>
        <translation>経路を複製</translation>
    </message>
    <message>
        <source>Delete</source>
        <translation>削除</translation>
    </message>
    <message>
        <source>Delete the selected route</source>
        <translation>選択した経路を削除します</translation>
    </message>
    <message>
        <source>Delete route</source>
        <translation>経路を削除</translation>
    </message>
    <message>
        <source>Spacing</source>
        <translation>間隔</translation>
    </message>
    <message>
        <source> m</source>
        <translation> m</translation>
    </message>
    <message>
        <source>Location spacing</source>
        <translation>地点の間隔</translation>
    </message>
    <message>
        <source>Distance between locations along the selected route</source>
        <translation>選択した経路に沿った地点間の距離</translation>
    </message>
    <message>
        <source>Snap to grid</source>
        <translation>グリッドにスナップ</translation>
    </message>
    <message>
        <source>Round new and moved vertices to the grid</source>
        <translation>追加・移動した頂点をグリッドに合わせます</translation>
    </message>
    <message>
        <source>%1 m</source>
        <translation>%1 m</translation>
    </message>
    <message>
        <source>Editable route</source>
        <translation>編集できる経路</translation>
    </message>
    <message>
        <source>Route of the world (reference)</source>
        <translation>ワールドの経路 (参照用)</translation>
    </message>
    <message>
        <source>Vertex</source>
        <translation>頂点</translation>
    </message>
    <message>
        <source>x </source>
        <translation>x </translation>
    </message>
    <message>
        <source>y </source>
        <translation>y </translation>
    </message>
    <message>
        <source>Vertex x</source>
        <translation>頂点の x</translation>
    </message>
    <message>
        <source>Vertex y</source>
        <translation>頂点の y</translation>
    </message>
    <message>
        <source>x of the selected vertex (click a vertex on the map to select it)</source>
        <translation>選択した頂点の x (地図上で頂点をクリックして選択)</translation>
    </message>
    <message>
        <source>y of the selected vertex (click a vertex on the map to select it)</source>
        <translation>選択した頂点の y (地図上で頂点をクリックして選択)</translation>
    </message>
    <message>
        <source>Vertex %1</source>
        <translation>頂点 %1</translation>
    </message>
    <message>
        <source>Heading</source>
        <translation>向き</translation>
    </message>
    <message>
        <source> deg</source>
        <translation> 度</translation>
    </message>
    <message>
        <source>Vertex heading</source>
        <translation>頂点の向き</translation>
    </message>
    <message>
        <source>Direction of the route leaving the selected vertex, counter-clockwise from east; typing one turns the rest of the route about the vertex</source>
        <translation>選択した頂点から出るルートの向き (東から反時計回り)。入力するとそれ以降のルートが頂点を中心に回転します</translation>
    </message>
    <message>
        <source>Set heading of vertex %1</source>
        <translation>頂点 %1 の向きを設定</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::ViewCanvas</name>
    <message>
        <source>no image</source>
        <translation>画像なし</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::ViewComparison</name>
    <message>
        <source>no location selected</source>
        <translation>地点が選択されていません</translation>
    </message>
    <message>
        <source>Object labels</source>
        <translation>物体ラベル</translation>
    </message>
    <message>
        <source>Actual</source>
        <translation>実画像</translation>
    </message>
    <message>
        <source>Proposed</source>
        <translation>提案手法</translation>
    </message>
    <message>
        <source>Scaling</source>
        <translation>スケーリング</translation>
    </message>
    <message>
        <source>%1 (%2 of %3)</source>
        <translation>%1 (%3 中 %2)</translation>
    </message>
    <message>
        <source>no actual view</source>
        <translation>実ビューなし</translation>
    </message>
    <message>
        <source>not generated</source>
        <translation>未生成</translation>
    </message>
    <message>
        <source>no actual view: no figures</source>
        <translation>実ビューなし: 数値なし</translation>
    </message>
    <message>
        <source>reference</source>
        <translation>基準</translation>
    </message>
    <message>
        <source>SSIM %1   labels %2</source>
        <translation>SSIM %1   ラベル %2</translation>
    </message>
</context>
<context>
    <name>viewseq::widgets::WindowLabelEditor</name>
    <message>
        <source>clear</source>
        <translation>消去</translation>
    </message>
    <message>
        <source>%1 (key %2)</source>
        <translation>%1 (キー %2)</translation>
    </message>
    <message>
        <source>Undo</source>
        <translation>元に戻す</translation>
    </message>
    <message>
        <source>Redo</source>
        <translation>やり直す</translation>
    </message>
    <message>
        <source>Train recogniser</source>
        <translation>認識器を学習</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>キャンセル</translation>
    </message>
    <message>
        <source>open an image to label its windows</source>
        <translation>画像を開いてウィンドウにラベルを付けてください</translation>
    </message>
    <message>
        <source>no image</source>
        <translation>画像なし</translation>
    </message>
    <message>
        <source>%1 of %2 windows labelled</source>
        <translation>%2 個中 %1 個のウィンドウにラベル付け済み</translation>
    </message>
    <message>
        <source>   painting: %1</source>
        <translation>   塗る: %1</translation>
    </message>
    <message>
        <source>Save a window-label file first: training reads the saved labels.</source>
        <translation>先にウィンドウラベルのファイルを保存してください: 学習は保存されたラベルを読み込みます。</translation>
    </message>
    <message>
        <source>recogniser trained</source>
        <translation>認識器を学習しました</translation>
    </message>
</context>
</TS>
